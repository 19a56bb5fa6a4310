#define EIGEN_RUNTIME_NO_MALLOC  // before Eigen: lets the test forbid Eigen's heap (see pose_ekf.cpp)
#include "pose/pose_ekf.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "core/rng.h"
#include "test/pose/pose_sim.h"
#include "test/support/alloc_counter.h"
#include "test/support/test_util.h"

namespace lagr::pose {
namespace {

using lagr::testing::Event;
using lagr::testing::PoseSimConfig;

struct RunResult {
  double rms_position_m = 0;
  double max_position_m = 0;
  double rms_yaw_rad = 0;
  double final_position_m = 0;
  double final_bias_error_radps = 0;
  double max_in_window_m = 0;  // max position error inside [window_from_s, window_to_s)
  PoseEkfStats stats;
};

double wrap(double a) { return std::remainder(a, 2 * M_PI); }

RunResult run(const PoseSimConfig& c, double window_from_s = -1, double window_to_s = -1,
              const PoseEkfParams& params = PoseEkfParams{}) {
  PoseEkf ekf;
  Error err;
  PoseEkfParams p = params;
  p.has_origin = true;
  p.origin_lat_deg = c.origin_lat_deg;
  p.origin_lon_deg = c.origin_lon_deg;
  p.origin_alt_m = 10;
  EXPECT_EQ(ekf.init(p, &err), Status::kOk) << err.message;
  const std::vector<Event> ev = lagr::testing::simulate_drive(c);
  RunResult r;
  double se = 0, sy = 0;
  int n = 0;
  for (const Event& e : ev) {
    Status s = Status::kOk;
    switch (e.kind) {
      case Event::kImu: s = ekf.add_imu(e.imu, &err); break;
      case Event::kOdo: s = ekf.add_odometry(e.odo, &err); break;
      case Event::kGps: s = ekf.add_gps(e.gps, &err); break;
    }
    EXPECT_TRUE(s == Status::kOk || s == Status::kNoData) << err.message;
    if (e.kind != Event::kGps || e.truth.t_s < 10) continue;  // score at GPS times after warm-up
    const msg::Pose2D pose = ekf.pose();
    const double pe = std::hypot(pose.x_m - e.truth.x_m, pose.y_m - e.truth.y_m);
    const double ye = wrap(pose.yaw_rad - e.truth.yaw_rad);
    se += pe * pe;
    sy += ye * ye;
    ++n;
    r.max_position_m = std::fmax(r.max_position_m, pe);
    if (e.truth.t_s >= window_from_s && e.truth.t_s < window_to_s) r.max_in_window_m = std::fmax(r.max_in_window_m, pe);
    r.final_position_m = pe;
  }
  r.rms_position_m = std::sqrt(se / n);
  r.rms_yaw_rad = std::sqrt(sy / n);
  r.final_bias_error_radps = std::fabs(ekf.state()(kGyroBias) - c.gyro_bias_radps);
  r.stats = ekf.stats();
  return r;
}

void print(const char* name, const RunResult& r) {
  printf("%s: position rms %.3f m, max %.3f m, yaw rms %.2f deg, bias error %.4f rad/s; GPS %llu fused %llu "
         "rejected; odometry speed %llu fused %llu rejected\n",
         name, r.rms_position_m, r.max_position_m, r.rms_yaw_rad * 180 / M_PI, r.final_bias_error_radps,
         static_cast<unsigned long long>(r.stats.gps.fused), static_cast<unsigned long long>(r.stats.gps.rejected),
         static_cast<unsigned long long>(r.stats.odo_speed.fused),
         static_cast<unsigned long long>(r.stats.odo_speed.rejected));
}

TEST(PoseEkf, TracksANominalDrive) {
  PoseSimConfig c;
  c.seed = lagr::testing::test_seed(11);
  SCOPED_TRACE(lagr::testing::seed_trace(c.seed));
  const RunResult r = run(c);
  print("nominal", r);
  // GPS alone is 1.5 m per axis (2.1 m radial); fused with odometry and gyro it is much better.
  // Measured at seed 11: rms 0.20 m, max 0.42 m; the bounds leave room for other seeds.
  EXPECT_LT(r.rms_position_m, 0.4);
  EXPECT_LT(r.max_position_m, 1.0);
  EXPECT_LT(r.rms_yaw_rad, 2.0 * M_PI / 180);
  EXPECT_LT(r.final_bias_error_radps, 0.003);
  EXPECT_EQ(r.stats.gps.forced, 0u);
  EXPECT_EQ(r.stats.relocalised, 0u);  // 1.5 m white noise at 5 Hz is not a jump
}

TEST(PoseEkf, RidesOutAOneMinuteGpsDropout) {
  PoseSimConfig c;
  c.seed = lagr::testing::test_seed(12);
  SCOPED_TRACE(lagr::testing::seed_trace(c.seed));
  c.gps_dropout_from_s = 100;
  c.gps_dropout_to_s = 160;
  const RunResult r = run(c, 100, 160);
  // Scored at GPS times only, so the window's error is the first fix after the dropout: the
  // dead-reckoned drift over 120 m of driving.
  print("60 s dropout", r);
  // Measured at seed 12: max 0.99 m, rms 0.21 m.
  EXPECT_LT(r.max_position_m, 2.5);
  EXPECT_LT(r.rms_position_m, 0.5);
  EXPECT_LT(r.final_position_m, 1.0);
  EXPECT_LE(r.stats.gps.forced, 0u);
  EXPECT_EQ(r.stats.relocalised, 0u);  // the dead-reckoned drift is under gps_jump_m
}

TEST(PoseEkf, RejectsGpsOutliers) {
  PoseSimConfig c;
  c.seed = lagr::testing::test_seed(13);
  SCOPED_TRACE(lagr::testing::seed_trace(c.seed));
  c.gps_outlier_fraction = 0.1;
  const RunResult r = run(c);
  print("10% GPS outliers", r);
  const double outliers = 0.1 * 300 * 5;
  EXPECT_GT(r.stats.gps.rejected, 0.8 * outliers);
  EXPECT_LT(r.stats.gps.rejected, 1.3 * outliers);
  // Measured at seed 13: rms 0.18 m, max 0.54 m.
  EXPECT_LT(r.rms_position_m, 0.4);
  EXPECT_LT(r.max_position_m, 1.2);
  EXPECT_EQ(r.stats.relocalised, 0u);  // lone outliers, however far, do not move the position
}

TEST(PoseEkf, RejectsWheelSlipBursts) {
  PoseSimConfig c;
  c.seed = lagr::testing::test_seed(14);
  SCOPED_TRACE(lagr::testing::seed_trace(c.seed));
  c.slip_fraction = 0.1;
  const RunResult r = run(c);
  print("10% of seconds slipping", r);
  // Measured at seed 14: rms 0.29 m, max 1.52 m (2.95 m and 10.6 m without the gate); over seeds
  // 1-5 rms 0.19-0.57 m, max up to 3.8 m (back-to-back bursts outlast reject_timeout_s).
  EXPECT_GT(r.stats.odo_speed.rejected, 500u);
  EXPECT_LT(r.rms_position_m, 0.8);
  EXPECT_LT(r.max_position_m, 5.0);
  // Without gating (a gate nothing fails), slip bursts pull the speed and the position off.
  PoseEkfParams open;
  open.gate_chi2_1dof = 1e6;
  const RunResult u = run(c, -1, -1, open);
  print("slipping, no gate", u);
  EXPECT_GT(u.rms_position_m, r.rms_position_m * 3);
}

TEST(PoseEkf, GpsCourseSetsTheYawAndOutputsUncertainty) {
  PoseEkf ekf;
  Error err;
  ASSERT_EQ(ekf.init(PoseEkfParams{}, &err), Status::kOk);
  EXPECT_FALSE(ekf.has_fix());
  msg::GpsFix f;
  f.t_us = 1000000;
  f.mode = 3;
  f.has_latlon = true;
  f.lat_deg = 40.0;
  f.lon_deg = -74.0;
  f.hdop = 1.2f;
  f.has_speed = true;
  f.speed_mps = 3;
  f.has_track = true;
  f.track_deg = 0;  // due north
  ASSERT_EQ(ekf.add_gps(f, &err), Status::kOk) << err.message;
  EXPECT_TRUE(ekf.has_fix());
  EXPECT_TRUE(ekf.yaw_known());
  EXPECT_TRUE(ekf.plane().has_origin());
  EXPECT_DOUBLE_EQ(ekf.plane().origin_lat_deg(), 40.0);  // the first fix is the origin
  const msg::Pose2D p = ekf.pose();
  EXPECT_NEAR(p.x_m, 0, 1e-6);
  EXPECT_NEAR(p.yaw_rad, M_PI / 2, 1e-9);
  EXPECT_NEAR(p.position_sigma_m, 2.0 * 1.2, 1e-3);
  EXPECT_NEAR(p.yaw_sigma_rad, 5 * M_PI / 180, 1e-6);
}

TEST(PoseEkf, BadInputChangesNothing) {
  PoseEkf ekf;
  Error err;
  ASSERT_EQ(ekf.init(PoseEkfParams{}, &err), Status::kOk);
  msg::WheelOdometry o;
  o.t_us = 5000000;
  o.left_mps = o.right_mps = 1;
  ASSERT_EQ(ekf.add_odometry(o, &err), Status::kOk);
  const StateVector before = ekf.state();
  const uint64_t t_before = ekf.t_us();
  msg::WheelOdometry bad = o;
  bad.t_us = 5100000;
  bad.left_mps = NAN;
  EXPECT_EQ(ekf.add_odometry(bad, &err), Status::kInvalidArgument);
  EXPECT_NE(strstr(err.message, "wheel speeds"), nullptr) << err.message;
  msg::ImuSample imu;
  imu.t_us = 5100000;
  imu.gyro_radps[2] = INFINITY;
  EXPECT_EQ(ekf.add_imu(imu, &err), Status::kInvalidArgument);
  msg::GpsFix f;
  f.t_us = 5100000;
  f.mode = 3;
  f.has_latlon = true;
  f.lat_deg = 91;
  EXPECT_EQ(ekf.add_gps(f, &err), Status::kInvalidArgument);
  EXPECT_FALSE(ekf.plane().has_origin()) << "a bad fix must not become the origin";
  f.lat_deg = 40;
  f.mode = 1;
  EXPECT_EQ(ekf.add_gps(f, &err), Status::kNoData);
  f.mode = 3;
  f.t_us = 4000000;  // a second older than the filter
  EXPECT_EQ(ekf.add_gps(f, &err), Status::kInvalidArgument);
  EXPECT_NE(strstr(err.message, "older than the filter"), nullptr) << err.message;
  EXPECT_FALSE(ekf.plane().has_origin());
  EXPECT_EQ(ekf.t_us(), t_before);
  EXPECT_TRUE(ekf.state() == before);
  PoseEkfParams p;
  p.gps_sigma_m = -1;
  EXPECT_EQ(ekf.init(p, &err), Status::kInvalidArgument);
}

TEST(PoseEkf, DoesNotLockItselfOutAfterAJump) {
  // The robot is carried 40 m while the filter is off: the GPS disagrees with every prediction.
  // (The jump test is off here: this is the gate's own way back.)
  PoseEkf ekf;
  Error err;
  PoseEkfParams params;
  params.gps_jump_m = 1e6;
  ASSERT_EQ(ekf.init(params, &err), Status::kOk);
  msg::GpsFix f;
  f.mode = 3;
  f.has_latlon = true;
  f.lat_deg = 40.0;
  f.lon_deg = -74.0;
  f.hdop = 1;
  int rejected = 0;
  for (int i = 0; i < 40; ++i) {
    f.t_us = 1000000 + i * 200000ull;
    if (i == 10) f.lat_deg += 40.0 / 111000;  // 40 m north
    msg::WheelOdometry o;
    o.t_us = f.t_us;
    ekf.add_odometry(o, &err);  // standing still
    rejected += ekf.add_gps(f, &err) == Status::kNoData;
  }
  // 5 Hz fixes: rejected for reject_timeout_s (2 s) after the jump, then believed.
  EXPECT_EQ(rejected, 10);
  EXPECT_EQ(ekf.stats().gps.forced, 1u);
  double e = 0, n = 0, u = 0;
  ekf.plane().to_enu(f.lat_deg, f.lon_deg, 0, &e, &n, &u);
  EXPECT_NEAR(ekf.pose().y_m, n, 1.0);
}

// A robot at rest, its heading from the compass, GPS at 2 Hz with 0.5 m of white noise and HDOP 1,
// and at t = 60 s it is carried jump_m east without its wheels turning (as the safety operator
// does).
struct CarryResult {
  uint64_t relocalised = 0;
  double error_after_m = 0;   // |filter - truth| 5 s after the carry
  double seconds_to_1m = -1;  // after the carry, until the filter is within 1 m of the truth
};

CarryResult carry(double jump_m, PoseEkfParams params, uint64_t seed) {
  PoseEkf ekf;
  Error err;
  params.initial_yaw_sigma_rad = 0.1;  // from the compass, as the driving loop starts it
  EXPECT_EQ(ekf.init(params, &err), Status::kOk);
  Rng rng(seed);
  msg::GpsFix f;
  f.mode = 3;
  f.has_latlon = true;
  f.hdop = 1;
  const double lat0 = 40.4433, lon0 = -79.9436;
  const double m_per_deg_lon = 111320.0 * std::cos(lat0 * M_PI / 180);
  CarryResult out;
  double e0 = 0, n0 = 0, u0 = 0;
  for (int i = 0; i < 2 * 120; ++i) {  // 120 s
    const double t_s = 1.0 + 0.5 * i;
    const double truth_e = t_s >= 60 ? jump_m : 0.0;
    f.t_us = static_cast<uint64_t>(t_s * 1e6);
    f.lat_deg = lat0 + 0.5 * rng.normal() / 111000.0;
    f.lon_deg = lon0 + (truth_e + 0.5 * rng.normal()) / m_per_deg_lon;
    msg::ImuSample imu;
    imu.t_us = f.t_us;
    EXPECT_EQ(ekf.add_imu(imu, &err), Status::kOk) << err.message;  // the gyro sees no turn
    msg::WheelOdometry o;
    o.t_us = f.t_us;
    EXPECT_EQ(ekf.add_odometry(o, &err), Status::kOk) << err.message;  // the wheels never turn
    ekf.add_gps(f, &err);
    if (i == 0) ekf.plane().to_enu(lat0, lon0, 0, &e0, &n0, &u0);
    const double error_m = std::hypot(ekf.pose().x_m - (e0 + truth_e), ekf.pose().y_m - n0);
    if (t_s >= 60 && out.seconds_to_1m < 0 && error_m < 1.0) out.seconds_to_1m = t_s - 60;
    if (std::fabs(t_s - 65) < 1e-9) out.error_after_m = error_m;
  }
  out.relocalised = ekf.stats().relocalised;
  return out;
}

TEST(PoseEkf, TakesACarryAtOnceThatTheGateWouldAbsorbSlowly) {
  const uint64_t seed = lagr::testing::test_seed(17);
  SCOPED_TRACE(lagr::testing::seed_trace(seed));
  PoseEkfParams without;
  without.gps_jump_m = 1e6;
  const CarryResult slow = carry(4.0, without, seed);
  const CarryResult fast = carry(4.0, PoseEkfParams{}, seed);
  printf("carried 4 m at rest: without the jump test %.2f m off after 5 s (within 1 m after %.1f s); with it "
         "%.2f m off after 5 s (within 1 m after %.1f s), %llu relocalisation\n",
         slow.error_after_m, slow.seconds_to_1m, fast.error_after_m, fast.seconds_to_1m,
         static_cast<unsigned long long>(fast.relocalised));
  // A 4 m jump is 2 sigma of one fix: the gate passes it, and a filter sure of a robot at rest
  // takes a sliver of each fix.
  EXPECT_EQ(slow.relocalised, 0u);
  EXPECT_GT(slow.error_after_m, 2.5);
  EXPECT_GT(slow.seconds_to_1m, 10.0);
  // The window is 3 s: the filter moves within it, and once.
  EXPECT_EQ(fast.relocalised, 1u);
  EXPECT_GE(fast.seconds_to_1m, 0.0);
  EXPECT_LE(fast.seconds_to_1m, 3.5);
  EXPECT_LT(fast.error_after_m, 1.0);
  // Under gps_jump_m nothing moves at once.
  EXPECT_EQ(carry(1.5, PoseEkfParams{}, seed).relocalised, 0u);
}

// Driving east at 1 m/s without a stop (too slow for the receiver's course to count), a gyro
// bias of gyro_bias_radps, the left wheel reading wheel_error long (a tyre a little off, or in
// scrub). Returns the worst heading error over the last minute of three. (The IMU's orientation
// rides along; the filter does not fuse it.)
double worst_heading_error(const PoseEkfParams& params, double gyro_bias_radps, double wheel_error, uint64_t seed) {
  PoseEkf ekf;
  Error err;
  PoseEkfParams p = params;
  p.initial_yaw_sigma_rad = 0.1;
  EXPECT_EQ(ekf.init(p, &err), Status::kOk);
  Rng rng(seed);
  const double lat0 = 40.4433, lon0 = -79.9436;
  const double m_per_deg_lon = 111320.0 * std::cos(lat0 * M_PI / 180);
  const double compass_bias_rad = 3.0 * M_PI / 180;
  double worst = 0;
  for (int k = 0; k < 180 * 100; ++k) {  // 180 s at 100 Hz
    const double t_s = 1.0 + 0.01 * k;
    const uint64_t t_us = static_cast<uint64_t>(t_s * 1e6 + 0.5);
    msg::ImuSample imu;
    imu.t_us = t_us;
    imu.gyro_radps[2] = static_cast<float>(gyro_bias_radps + 0.003 * rng.normal());
    imu.has_orientation = true;
    imu.yaw_rad = static_cast<float>(compass_bias_rad + 0.01 * rng.normal());
    ekf.add_imu(imu, &err);
    msg::WheelOdometry o;
    o.t_us = t_us;
    o.left_mps = static_cast<float>(1.0 + wheel_error);
    o.right_mps = 1.0f;
    ekf.add_odometry(o, &err);
    if (k % 50 == 0) {
      msg::GpsFix f;
      f.t_us = t_us;
      f.mode = 3;
      f.has_latlon = true;
      f.hdop = 1;
      f.lat_deg = lat0 + 0.5 * rng.normal() / 111000.0;
      f.lon_deg = lon0 + (t_s + 0.5 * rng.normal()) / m_per_deg_lon;
      f.has_speed = f.has_track = true;
      f.speed_mps = 1.0f;
      f.track_deg = 90.0f;
      ekf.add_gps(f, &err);
    }
    if (t_s > 120) worst = std::fmax(worst, std::fabs(wrap(ekf.pose().yaw_rad)));
  }
  return worst;
}

TEST(PoseEkf, WheelsThatDisagreeDoNotTurnTheHeading) {
  // A filter that took the moving wheels' yaw rate for the gyro's bias turned 117 deg in 3 minutes
  // on a 3% tyre error: the wheels' rate is fused only at rest now.
  const uint64_t seed = lagr::testing::test_seed(18);
  SCOPED_TRACE(lagr::testing::seed_trace(seed));
  const double worst = worst_heading_error(PoseEkfParams{}, 0.0, 0.03, seed);
  printf("3%% wheel error, 120-180 s: worst heading error %.1f deg\n", worst * 180 / M_PI);
  EXPECT_LT(worst, 3.0 * M_PI / 180);
}

TEST(PoseEkf, MakesNoHeapAllocation) {
  PoseSimConfig c;
  c.duration_s = 20;
  const std::vector<Event> ev = lagr::testing::simulate_drive(c);
  PoseEkf ekf;
  Error err;
  ASSERT_EQ(ekf.init(PoseEkfParams{}, &err), Status::kOk);
  lagr::testing::AllocCounter count;
  Eigen::internal::set_is_malloc_allowed(false);
  for (const Event& e : ev) {
    if (e.kind == Event::kImu) ekf.add_imu(e.imu, &err);
    if (e.kind == Event::kOdo) ekf.add_odometry(e.odo, &err);
    if (e.kind == Event::kGps) ekf.add_gps(e.gps, &err);
    ekf.predict_to(e.imu.t_us + e.odo.t_us + e.gps.t_us);
    (void)ekf.pose();
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(count.allocations(), 0u);
  // A figure, not an assertion: the cost of one message (IMU 100 Hz, odometry 50 Hz, GPS 5 Hz,
  // with their predictions), median of 5 passes over the 20 s drive.
  std::vector<double> ns;
  for (int rep = 0; rep < 5; ++rep) {
    PoseEkf timed;
    timed.init(PoseEkfParams{}, &err);
    const auto t0 = std::chrono::steady_clock::now();
    for (const Event& e : ev) {
      if (e.kind == Event::kImu) timed.add_imu(e.imu, &err);
      if (e.kind == Event::kOdo) timed.add_odometry(e.odo, &err);
      if (e.kind == Event::kGps) timed.add_gps(e.gps, &err);
    }
    ns.push_back(std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now() - t0).count() / ev.size());
  }
  std::sort(ns.begin(), ns.end());
  printf("bench: pose_ekf_ns_per_message=%.0f (%zu messages)\n", ns[2], ev.size());
  EXPECT_GT(ekf.stats().gps.fused, 90u);
}

TEST(PoseEkf, ReadsItsConfig) {
  static Config cfg;
  Error err;
  const char text[] = "[pose]\ngps_sigma_m = 3\ntrack_width_m = 0.8\norigin_lat_deg = 40.5\norigin_lon_deg = -74.1\n";
  ASSERT_EQ(cfg.parse(text, sizeof text - 1, "p.conf", &err), Status::kOk);
  PoseEkfParams p;
  ASSERT_EQ(read_pose_ekf_params(&cfg, &p, &err), Status::kOk) << err.message;
  EXPECT_EQ(cfg.check_all_used(&err), Status::kOk) << err.message;
  EXPECT_EQ(p.gps_sigma_m, 3);
  EXPECT_EQ(p.track_width_m, 0.8);
  EXPECT_TRUE(p.has_origin);
  EXPECT_EQ(p.origin_lon_deg, -74.1);
  const char half[] = "[pose]\norigin_lat_deg = 40.5\n";
  ASSERT_EQ(cfg.parse(half, sizeof half - 1, "p.conf", &err), Status::kOk);
  EXPECT_EQ(read_pose_ekf_params(&cfg, &p, &err), Status::kInvalidArgument);
}

}  // namespace
}  // namespace lagr::pose
