// The pose EKF (see pose_ekf.h for the model). Eigen is told to refuse run-time allocation here:
// every matrix is fixed-size, and the no-heap test turns the check on.
#define EIGEN_RUNTIME_NO_MALLOC
#include "pose/pose_ekf.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

namespace lagr::pose {
namespace {

using Row = Eigen::Matrix<double, 1, kStateDim>;
using Col = Eigen::Matrix<double, kStateDim, 1>;

constexpr double kDegToRad = M_PI / 180.0;
constexpr double kInitialSpeedSigmaMps = 1.0;
constexpr double kInitialBiasSigmaRadps = 0.02;
constexpr double kInitialPositionSigmaM = 1000.0;  // before the first fix the position is the start
constexpr double kPositionWalkM2PerS = 1e-4;       // a little process noise keeps P well conditioned
constexpr double kMaxWheelSpeedMps = 20.0;
constexpr double kMaxGyroRadps = 35.0;
constexpr double kYawFromTrackMinSigmas = 8.0;  // heading from fixes this many GPS sigmas apart
constexpr double kAtRestMps = 0.02;             // both wheels slower: the robot stands
constexpr int kMinJumpFixes = 4;                // the jump test needs at least this many
// The jump's significance (2 dof, p = 0.01): the median and gps_jump_m keep false alarms rare.
constexpr double kJumpChi2 = 9.21;
constexpr double kJumpMaxYawSigmaRad = 0.5;  // the jump test waits for a heading this sure

double wrap_pi(double a) {
  a = std::fmod(a + M_PI, 2 * M_PI);
  if (a < 0) a += 2 * M_PI;
  return a - M_PI;
}

bool positive(double v) { return std::isfinite(v) && v > 0; }

}  // namespace

Status read_pose_ekf_params(Config* cfg, PoseEkfParams* out, Error* err) {
  const PoseEkfParams d;
  *out = d;
  struct Key {
    const char* name;
    double* field;
    double lo, hi;
  };
  const Key keys[] = {
      {"pose.gyro_noise_radps", &out->gyro_noise_radps, 1e-6, 1.0},
      {"pose.gyro_bias_walk_radps2", &out->gyro_bias_walk_radps2, 1e-9, 0.1},
      {"pose.accel_noise_mps2", &out->accel_noise_mps2, 1e-3, 50.0},
      {"pose.odo_speed_sigma_mps", &out->odo_speed_sigma_mps, 1e-4, 10.0},
      {"pose.odo_yaw_rate_sigma_radps", &out->odo_yaw_rate_sigma_radps, 1e-4, 10.0},
      {"pose.track_width_m", &out->track_width_m, 0.1, 5.0},
      {"pose.gps_sigma_m", &out->gps_sigma_m, 0.01, 100.0},
      {"pose.gps_speed_sigma_mps", &out->gps_speed_sigma_mps, 0.01, 10.0},
      {"pose.gps_track_sigma_deg", &out->gps_track_sigma_deg, 0.1, 90.0},
      {"pose.gps_track_min_speed_mps", &out->gps_track_min_speed_mps, 0.0, 20.0},
      {"pose.gate_chi2_1dof", &out->gate_chi2_1dof, 1.0, 1e6},
      {"pose.gate_chi2_2dof", &out->gate_chi2_2dof, 1.0, 1e6},
      {"pose.initial_yaw_rad", &out->initial_yaw_rad, -2 * M_PI, 2 * M_PI},
      {"pose.initial_yaw_sigma_rad", &out->initial_yaw_sigma_rad, 1e-4, 10.0},
  };
  Status s = Status::kOk;
  for (const Key& k : keys) {
    if ((s = cfg->get_double(k.name, *k.field, k.lo, k.hi, k.field, err)) != Status::kOk) return s;
  }
  if ((s = cfg->get_double("pose.reject_timeout_s", d.reject_timeout_s, 0.01, 3600.0, &out->reject_timeout_s, err)) !=
      Status::kOk)
    return s;
  if ((s = cfg->get_double("pose.gps_jump_m", d.gps_jump_m, 0.1, 1000.0, &out->gps_jump_m, err)) != Status::kOk) return s;
  if ((s = cfg->get_double("pose.gps_jump_window_s", d.gps_jump_window_s, 0.5, 30.0, &out->gps_jump_window_s, err)) !=
      Status::kOk)
    return s;
  const bool lat = cfg->has("pose.origin_lat_deg"), lon = cfg->has("pose.origin_lon_deg");
  if (lat != lon) {
    return fail(err, Status::kInvalidArgument, "%s: [pose] needs both origin_lat_deg and origin_lon_deg", cfg->source());
  }
  if (lat) {
    out->has_origin = true;
    if ((s = cfg->get_double("pose.origin_lat_deg", 0, -90, 90, &out->origin_lat_deg, err)) != Status::kOk) return s;
    if ((s = cfg->get_double("pose.origin_lon_deg", 0, -180, 360, &out->origin_lon_deg, err)) != Status::kOk) return s;
  }
  return cfg->get_double("pose.origin_alt_m", 0, -1000, 10000, &out->origin_alt_m, err);
}

Status PoseEkf::init(const PoseEkfParams& params, Error* err) {
  const double sigmas[] = {params.gyro_noise_radps,    params.gyro_bias_walk_radps2, params.accel_noise_mps2,
                           params.odo_speed_sigma_mps, params.odo_yaw_rate_sigma_radps, params.track_width_m,
                           params.gps_sigma_m,         params.gps_speed_sigma_mps,   params.gps_track_sigma_deg,
                           params.gate_chi2_1dof,      params.gate_chi2_2dof,        params.initial_yaw_sigma_rad,
                           params.reject_timeout_s};
  for (double v : sigmas) {
    if (!positive(v)) return fail(err, Status::kInvalidArgument, "pose: noise, width and gate parameters must be > 0");
  }
  if (!std::isfinite(params.initial_yaw_rad)) return fail(err, Status::kInvalidArgument, "pose: initial yaw not finite");
  if (!positive(params.gps_jump_window_s) || !positive(params.gps_jump_m)) {
    return fail(err, Status::kInvalidArgument, "pose: gps_jump_window_s and gps_jump_m must be > 0");
  }
  p_ = params;
  plane_ = LocalTangentPlane{};
  if (params.has_origin) {
    Status s = plane_.set_origin(params.origin_lat_deg, params.origin_lon_deg, params.origin_alt_m, err);
    if (s != Status::kOk) return s;
  }
  s_ = StateVector::Zero();
  s_(kYaw) = wrap_pi(params.initial_yaw_rad);
  P_ = StateMatrix::Zero();
  P_(kX, kX) = P_(kY, kY) = kInitialPositionSigmaM * kInitialPositionSigmaM;
  P_(kYaw, kYaw) = params.initial_yaw_sigma_rad * params.initial_yaw_sigma_rad;
  P_(kSpeed, kSpeed) = kInitialSpeedSigmaMps * kInitialSpeedSigmaMps;
  P_(kGyroBias, kGyroBias) = kInitialBiasSigmaRadps * kInitialBiasSigmaRadps;
  t_us_ = 0;
  started_ = has_fix_ = yaw_known_ = have_gyro_ = false;
  gyro_z_radps_ = wheel_yaw_rate_radps_ = 0;
  jump_count_ = jump_first_ = 0;
  stats_ = PoseEkfStats{};
  return Status::kOk;
}

void PoseEkf::propagate(double dt) {
  const double rate = have_gyro_ ? gyro_z_radps_ - s_(kGyroBias) : wheel_yaw_rate_radps_;
  const double v = s_(kSpeed);
  const double mid = s_(kYaw) + 0.5 * rate * dt;
  const double c = std::cos(mid), sn = std::sin(mid);
  StateMatrix F = StateMatrix::Identity();
  F(kX, kYaw) = -v * sn * dt;
  F(kX, kSpeed) = c * dt;
  F(kY, kYaw) = v * c * dt;
  F(kY, kSpeed) = sn * dt;
  if (have_gyro_) {
    F(kYaw, kGyroBias) = -dt;
    F(kX, kGyroBias) = v * sn * 0.5 * dt * dt;
    F(kY, kGyroBias) = -v * c * 0.5 * dt * dt;
  }
  s_(kX) += v * c * dt;
  s_(kY) += v * sn * dt;
  s_(kYaw) = wrap_pi(s_(kYaw) + rate * dt);
  StateMatrix Q = StateMatrix::Zero();
  Q(kX, kX) = Q(kY, kY) = kPositionWalkM2PerS * dt;
  Q(kYaw, kYaw) = (have_gyro_ ? p_.gyro_noise_radps * p_.gyro_noise_radps
                              : p_.odo_yaw_rate_sigma_radps * p_.odo_yaw_rate_sigma_radps) * dt;
  Q(kSpeed, kSpeed) = p_.accel_noise_mps2 * p_.accel_noise_mps2 * dt;
  Q(kGyroBias, kGyroBias) = p_.gyro_bias_walk_radps2 * p_.gyro_bias_walk_radps2 * dt;
  P_ = F * P_ * F.transpose() + Q;
}

void PoseEkf::predict_to(uint64_t now_us) {
  if (!started_) {
    started_ = true;
    t_us_ = now_us;
    return;
  }
  while (now_us > t_us_) {
    const uint64_t step = now_us - t_us_ > kMaxStepUs ? kMaxStepUs : now_us - t_us_;
    propagate(static_cast<double>(step) * 1e-6);
    t_us_ += step;
  }
}

bool PoseEkf::advance(uint64_t t_us, Error* err, const char* what) {
  if (!fresh(t_us, err, what)) return false;
  predict_to(t_us);
  return true;
}

bool PoseEkf::fresh(uint64_t t_us, Error* err, const char* what) {
  if (started_ && t_us + kMaxLagUs < t_us_) {
    ++stats_.stale_refused;
    fail(err, Status::kInvalidArgument, "pose: %s at t=%llu us is %.3f s older than the filter", what,
         static_cast<unsigned long long>(t_us), (t_us_ - t_us) * 1e-6);
    return false;
  }
  return true;
}

void PoseEkf::joseph(const Col& K, const Row& H, double r) {
  const StateMatrix IKH = StateMatrix::Identity() - K * H;
  P_ = IKH * P_ * IKH.transpose() + (K * r) * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose());
}

bool PoseEkf::reject_stands(SensorCounts* c) {
  if (c->rejecting_since_us == 0) c->rejecting_since_us = t_us_ ? t_us_ : 1;
  const double rejecting_s = static_cast<double>(t_us_ - c->rejecting_since_us) * 1e-6;
  if (rejecting_s < p_.reject_timeout_s) {
    ++c->rejected;
    return true;
  }
  return false;
}

Status PoseEkf::update1(double y, const Row& H, double r, SensorCounts* c, int inflate_index, Error* err,
                        const char* what) {
  double S = (H * P_ * H.transpose())(0, 0) + r;
  const double d2 = y * y / S;
  bool forced = false;
  if (d2 > p_.gate_chi2_1dof) {
    if (reject_stands(c)) {
      return fail(err, Status::kNoData, "pose: %s rejected, innovation %.3g at %.1f sigma", what, y, std::sqrt(d2));
    }
    P_(inflate_index, inflate_index) += y * y;  // the filter, not the sensor, has been wrong
    S = (H * P_ * H.transpose())(0, 0) + r;
    forced = true;
  }
  c->rejecting_since_us = 0;
  const Col K = P_ * H.transpose() / S;
  s_ += K * y;
  s_(kYaw) = wrap_pi(s_(kYaw));
  joseph(K, H, r);
  ++c->fused;
  if (forced) ++c->forced;
  return Status::kOk;
}

Status PoseEkf::add_imu(const msg::ImuSample& imu, Error* err) {
  const double wz = imu.gyro_radps[2];
  if (!std::isfinite(wz) || std::fabs(wz) > kMaxGyroRadps) {
    return fail(err, Status::kInvalidArgument, "pose: IMU yaw rate %g rad/s is not a rate", wz);
  }
  if (!advance(imu.t_us, err, "IMU sample")) return Status::kInvalidArgument;
  if (!have_gyro_) {
    have_gyro_ = true;
  }
  gyro_z_radps_ = wz;
  ++stats_.imu_samples;
  return Status::kOk;
}

void PoseEkf::set_heading(double yaw_rad, double sigma_rad) {
  s_(kYaw) = wrap_pi(yaw_rad);
  for (int i = 0; i < kStateDim; ++i) P_(kYaw, i) = P_(i, kYaw) = 0;
  P_(kYaw, kYaw) = sigma_rad * sigma_rad;
}

Status PoseEkf::add_odometry(const msg::WheelOdometry& odo, Error* err) {
  const double l = odo.left_mps, r = odo.right_mps;
  if (!std::isfinite(l) || !std::isfinite(r) || std::fabs(l) > kMaxWheelSpeedMps || std::fabs(r) > kMaxWheelSpeedMps) {
    return fail(err, Status::kInvalidArgument, "pose: wheel speeds (%g, %g) m/s are not speeds", l, r);
  }
  if (!advance(odo.t_us, err, "odometry")) return Status::kInvalidArgument;
  const double v_wheels = 0.5 * (l + r);
  const double rate_wheels = (r - l) / p_.track_width_m;
  wheel_yaw_rate_radps_ = rate_wheels;
  Row H = Row::Zero();
  H(kSpeed) = 1;
  Status s = update1(v_wheels - s_(kSpeed), H, p_.odo_speed_sigma_mps * p_.odo_speed_sigma_mps, &stats_.odo_speed,
                     kSpeed, err, "odometry speed");
  if (have_gyro_ && s == Status::kOk && std::fabs(l) < kAtRestMps && std::fabs(r) < kAtRestMps) {
    // At rest the wheels' yaw rate (zero) measures gyro - bias. Not while moving: a tyre 1% off
    // or a wheel slipping in scrub makes it a steady false turn, which the filter would take for
    // bias and turn its heading by.
    Row Hb = Row::Zero();
    Hb(kGyroBias) = -1;
    Error err2;
    const Status s2 = update1(rate_wheels - (gyro_z_radps_ - s_(kGyroBias)), Hb,
                              p_.odo_yaw_rate_sigma_radps * p_.odo_yaw_rate_sigma_radps, &stats_.odo_yaw_rate,
                              kGyroBias, &err2, "odometry yaw rate");
    if (s == Status::kOk && s2 != Status::kOk) {
      if (err) *err = err2;
      s = s2;
    }
  }
  return s;
}

Status PoseEkf::add_gps(const msg::GpsFix& fix, Error* err) {
  if (fix.mode < 2 || !fix.has_latlon) {
    ++stats_.gps_no_fix;
    return fail(err, Status::kNoData, "pose: GPS message without a fix (mode %d)", fix.mode);
  }
  if (!std::isfinite(fix.lat_deg) || !std::isfinite(fix.lon_deg) || std::fabs(fix.lat_deg) > 90 ||
      fix.lon_deg < -180 || fix.lon_deg > 360 || !(fix.hdop >= 0) || fix.hdop > 100 ||
      (fix.has_speed && !(fix.speed_mps >= 0 && fix.speed_mps < 100)) ||
      (fix.has_track && !std::isfinite(fix.track_deg))) {
    return fail(err, Status::kInvalidArgument, "pose: GPS fix (%.7f, %.7f) hdop %g speed %g track %g is malformed",
                fix.lat_deg, fix.lon_deg, fix.hdop, fix.speed_mps, fix.track_deg);
  }
  if (!fresh(fix.t_us, err, "GPS fix")) return Status::kInvalidArgument;
  const double alt = fix.has_alt && std::isfinite(fix.alt_m) ? fix.alt_m : 0.0;
  if (!plane_.has_origin()) {
    Status s = plane_.set_origin(fix.lat_deg, fix.lon_deg, alt, err);
    if (s != Status::kOk) return s;
  }
  double e = 0, n = 0, u = 0;
  plane_.to_enu(fix.lat_deg, fix.lon_deg, plane_.origin_alt_m(), &e, &n, &u);
  if (std::hypot(e, n) > 1e6) {
    return fail(err, Status::kInvalidArgument, "pose: GPS fix (%.7f, %.7f) is %.0f km from the origin", fix.lat_deg,
                fix.lon_deg, std::hypot(e, n) / 1000);
  }
  predict_to(fix.t_us);
  const double hdop = fix.hdop > 0 ? (fix.hdop < 1 ? 1.0 : fix.hdop) : 2.0;
  const double sigma = p_.gps_sigma_m * hdop;
  const double r = sigma * sigma;
  if (!has_fix_) {
    // The first fix places the robot; cross-covariances with the position are meaningless before.
    s_(kX) = e;
    s_(kY) = n;
    for (int i = 0; i < kStateDim; ++i) P_(kX, i) = P_(i, kX) = P_(kY, i) = P_(i, kY) = 0;
    P_(kX, kX) = P_(kY, kY) = r;
    has_fix_ = true;
    ++stats_.gps.fused;
    yaw_anchor_e_m_ = e;
    yaw_anchor_n_m_ = n;
  } else {
    Eigen::Matrix<double, 2, kStateDim> H = Eigen::Matrix<double, 2, kStateDim>::Zero();
    H(0, kX) = 1;
    H(1, kY) = 1;
    const Eigen::Vector2d y(e - s_(kX), n - s_(kY));
    Eigen::Matrix2d S = H * P_ * H.transpose() + Eigen::Matrix2d::Identity() * r;
    double d2 = y.dot(S.inverse() * y);
    SensorCounts& c = stats_.gps;
    bool forced = false;
    if (d2 > p_.gate_chi2_2dof) {
      if (test_for_jump(fix.t_us, y, 0.5 * S.trace(), Eigen::Vector2d::Zero())) {
        c.rejecting_since_us = 0;
        ++c.fused;
        return Status::kOk;
      }
      if (reject_stands(&c)) {
        return fail(err, Status::kNoData, "pose: GPS fix rejected, %.1f m from the prediction at %.1f sigma", y.norm(),
                    std::sqrt(d2));
      }
      P_(kX, kX) += y(0) * y(0);
      P_(kY, kY) += y(1) * y(1);
      S = H * P_ * H.transpose() + Eigen::Matrix2d::Identity() * r;
      forced = true;
    }
    c.rejecting_since_us = 0;
    const Eigen::Matrix<double, kStateDim, 2> K = P_ * H.transpose() * S.inverse();
    const Col dx = K * y;
    const double s2 = 0.5 * S.trace();
    s_ += dx;
    s_(kYaw) = wrap_pi(s_(kYaw));
    const StateMatrix IKH = StateMatrix::Identity() - K * H;
    P_ = IKH * P_ * IKH.transpose() + (K * r) * K.transpose();
    P_ = 0.5 * (P_ + P_.transpose());
    ++c.fused;
    if (forced) {
      ++c.forced;
      jump_count_ = 0;  // the forced fix has moved the filter already
    } else {
      test_for_jump(fix.t_us, y, s2, Eigen::Vector2d(dx(kX), dx(kY)));
    }
  }
  if (!yaw_known_ && !(fix.has_track && fix.has_speed)) {
    // No course from the receiver: take the heading of the track once the fixes have moved far
    // enough for their noise to matter little (sigma_yaw ~ sqrt(2) sigma / distance).
    const double de = e - yaw_anchor_e_m_, dn = n - yaw_anchor_n_m_;
    const double d = std::hypot(de, dn);
    if (d >= kYawFromTrackMinSigmas * sigma) {
      s_(kYaw) = std::atan2(dn, de);
      if (s_(kSpeed) < 0) s_(kSpeed) = -s_(kSpeed);  // the wheels cannot tell; forward is likelier
      for (int i = 0; i < kStateDim; ++i) P_(kYaw, i) = P_(i, kYaw) = 0;
      const double sy = std::sqrt(2.0) * sigma / d;
      P_(kYaw, kYaw) = sy * sy;
      yaw_known_ = true;
    }
  }
  if (fix.has_speed && fix.has_track && fix.speed_mps >= p_.gps_track_min_speed_mps && s_(kSpeed) >= 0) {
    const double yaw_gps = wrap_pi(M_PI / 2 - fix.track_deg * kDegToRad);
    const double sy = p_.gps_track_sigma_deg * kDegToRad;
    if (!yaw_known_) {
      s_(kYaw) = yaw_gps;
      for (int i = 0; i < kStateDim; ++i) P_(kYaw, i) = P_(i, kYaw) = 0;
      P_(kYaw, kYaw) = sy * sy;
      yaw_known_ = true;
      ++stats_.gps_track.fused;
    } else {
      Row H = Row::Zero();
      H(kYaw) = 1;
      Error ignored;
      update1(wrap_pi(yaw_gps - s_(kYaw)), H, sy * sy, &stats_.gps_track, kYaw, &ignored, "GPS course");
    }
    Row Hv = Row::Zero();
    Hv(kSpeed) = 1;
    Error ignored;
    update1(fix.speed_mps - s_(kSpeed), Hv, p_.gps_speed_sigma_mps * p_.gps_speed_sigma_mps, &stats_.gps_speed, kSpeed,
            &ignored, "GPS speed");
  }
  return Status::kOk;
}

bool PoseEkf::test_for_jump(uint64_t t_us, const Eigen::Vector2d& y, double s2, const Eigen::Vector2d& c) {
  // While the heading is a guess, disagreement is the heading's, not a jump.
  if (P_(kYaw, kYaw) > kJumpMaxYawSigmaRad * kJumpMaxYawSigmaRad) {
    jump_count_ = 0;
    return false;
  }
  const uint64_t window_us = static_cast<uint64_t>(p_.gps_jump_window_s * 1e6);
  if (jump_count_ == kMaxJumpFixes) {  // a receiver faster than the ring: the oldest goes
    jump_first_ = (jump_first_ + 1) % kMaxJumpFixes;
    --jump_count_;
  }
  jump_[(jump_first_ + jump_count_) % kMaxJumpFixes] = JumpFix{t_us, y, c, s2};
  ++jump_count_;
  while (jump_count_ > 1 && jump_[jump_first_].t_us + window_us < t_us) {
    jump_first_ = (jump_first_ + 1) % kMaxJumpFixes;
    --jump_count_;
  }
  const uint64_t span_us = t_us - jump_[jump_first_].t_us;
  if (jump_count_ < kMinJumpFixes || span_us < window_us * 4 / 5) return false;
  // Oldest first: each innovation plus the corrections made since the oldest fix is what that fix
  // said against the position the filter had then. The median of those, per axis, so that lone
  // outliers (multipath) cannot add up to a jump: more than half the window must agree.
  Eigen::Vector2d since = Eigen::Vector2d::Zero();
  double s2_sum = 0;
  for (int k = 0; k < jump_count_; ++k) {
    const JumpFix& f = jump_[(jump_first_ + k) % kMaxJumpFixes];
    jump_e_[k] = f.y(0) + since(0);
    jump_n_[k] = f.y(1) + since(1);
    since += f.c;
    s2_sum += f.s2;
  }
  const int n = jump_count_;
  std::nth_element(jump_e_, jump_e_ + n / 2, jump_e_ + n);
  std::nth_element(jump_n_, jump_n_ + n / 2, jump_n_ + n);
  const Eigen::Vector2d median(jump_e_[n / 2], jump_n_[n / 2]);
  // Per axis, the innovations taken as independent; a median's variance is pi/2 a mean's.
  const double median_var = 0.5 * M_PI * s2_sum / n / n;
  if (median.norm() < p_.gps_jump_m || median.squaredNorm() / median_var < kJumpChi2) return false;
  // Move to where the fixes put the robot: the median, less what the corrections already moved.
  const Eigen::Vector2d move = median - since;
  last_jump_ = median;
  s_(kX) += move(0);
  s_(kY) += move(1);
  for (int i = 0; i < kStateDim; ++i) P_(kX, i) = P_(i, kX) = P_(kY, i) = P_(i, kY) = 0;
  P_(kX, kX) = P_(kY, kY) = median_var;
  jump_count_ = 0;
  ++stats_.relocalised;
  return true;
}

msg::Pose2D PoseEkf::pose() const {
  msg::Pose2D p;
  p.t_us = t_us_;
  p.x_m = s_(kX);
  p.y_m = s_(kY);
  p.yaw_rad = s_(kYaw);
  p.speed_mps = static_cast<float>(s_(kSpeed));
  p.yaw_rate_radps = static_cast<float>(have_gyro_ ? gyro_z_radps_ - s_(kGyroBias) : wheel_yaw_rate_radps_);
  p.position_sigma_m = static_cast<float>(std::sqrt(0.5 * (P_(kX, kX) + P_(kY, kY))));
  p.yaw_sigma_rad = static_cast<float>(std::sqrt(P_(kYaw, kYaw)));
  return p;
}

}  // namespace lagr::pose
