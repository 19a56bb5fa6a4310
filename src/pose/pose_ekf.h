// The robot's 2-D pose from wheel odometry, the IMU's yaw rate and GPS: a small EKF.
//
// State s = [x_m, y_m, yaw_rad, v_mps, gyro_bias_radps] in the local tangent plane (x east, y north,
// yaw counter-clockwise from east; local_tangent_plane.h documents the origin).
//   Prediction, in steps of at most 20 ms: the gyro's z rate minus the bias turns the yaw; the
//   speed moves x, y along the mid-step heading; v and the bias are random walks (accel_noise_mps2,
//   gyro_bias_walk_radps2). Before any IMU sample the wheels' yaw rate turns the yaw instead.
//   Odometry: speed (l + r) / 2 against v; at rest (both wheels under 2 cm/s) also the yaw rate
//   (r - l) / track_width against gyro - bias, which makes the bias observable. Not while moving:
//   a tyre a little off or a wheel slipping makes the wheels' yaw rate a steady false turn.
//   GPS: the fix's ENU position (sigma gps_sigma_m x HDOP); when moving faster than
//   gps_track_min_speed_mps, its speed against |v| and its course against yaw. The first course
//   sets the yaw outright (until then yaw_known() is false and the yaw is the caller's guess); a
//   receiver that sends no course gets its yaw from the direction of travel between the first fix
//   and the first one 8 GPS sigmas away.
// Robustness: every update is gated on its innovation's Mahalanobis distance (chi-square at
// gate_chi2_1dof / gate_chi2_2dof), so a GPS outlier (multipath) or a wheel slip is rejected and
// counted, not fused. A dropout just lets the covariance grow, which widens the gate. So the filter
// cannot lock itself out after being wrong, a sensor rejected without a break for reject_timeout_s
// is believed again: its next rejected measurement inflates that state's variance by the
// innovation squared and is fused. An odometry sample whose speed is rejected (slip) does not
// update the yaw rate either.
// Jumps: a robot carried (or towed, or slid) while the wheels did not turn leaves the filter
// confident and wrong, and a small jump passes the gate, so the filter would absorb it over
// minutes. So the innovations of the last gps_jump_window_s are kept, each taken back to the
// position the filter had at the oldest of them (the GPS corrections since are added back); when
// the window is full (at least 4 fixes spanning 80% of it) and their median (per axis, so more
// than half the window must agree: lone outliers never add up to a jump) is at least gps_jump_m
// and significant (chi-square at p = 0.01) the position is moved by it at once and counted
// (stats().relocalised). The window is seconds, not fixes, so a faster
// receiver averages more fixes and its false alarms stay as rare. Not while the heading is
// a guess (sigma over 0.5 rad): then the disagreement is the heading's.
//
// Time is an input: every message carries t_us; the filter predicts to it. A message older than
// the filter by up to kMaxLagUs is fused at the filter's time (its error is small at robot speeds);
// older than that it is refused. No heap: fixed-size Eigen types only.
#pragma once

#include <Eigen/Core>
#include <cstdint>

#include "core/config.h"
#include "core/status.h"
#include "msg/sensors.h"
#include "pose/local_tangent_plane.h"

namespace lagr::pose {

constexpr int kStateDim = 5;
enum StateIndex : int { kX = 0, kY = 1, kYaw = 2, kSpeed = 3, kGyroBias = 4 };
using StateVector = Eigen::Matrix<double, kStateDim, 1>;
using StateMatrix = Eigen::Matrix<double, kStateDim, kStateDim>;

struct PoseEkfParams {
  double gyro_noise_radps = 0.01;          // gyro white noise, rad/s per sqrt(Hz)
  double gyro_bias_walk_radps2 = 2e-4;     // bias random walk, rad/s per sqrt(s)
  double accel_noise_mps2 = 0.5;           // speed random walk, m/s per sqrt(s)
  double odo_speed_sigma_mps = 0.05;
  double odo_yaw_rate_sigma_radps = 0.05;
  double track_width_m = 0.6;              // wheel separation, for the wheels' yaw rate
  double gps_sigma_m = 2.0;                // per axis at HDOP 1 (HDOP unknown counts as 2)
  double gps_speed_sigma_mps = 0.3;
  double gps_track_sigma_deg = 5.0;
  double gps_track_min_speed_mps = 1.5;
  double gate_chi2_1dof = 10.83;           // p = 0.001
  double gate_chi2_2dof = 13.82;           // p = 0.001
  double reject_timeout_s = 2.0;           // longer than a slip burst, shorter than being lost
  double gps_jump_window_s = 3.0;          // the jump test's window (6 fixes at 2 Hz)
  double gps_jump_m = 2.5;                 // a mean disagreement this large moves the position
  double initial_yaw_rad = 0.0;            // the guess until a GPS course arrives
  double initial_yaw_sigma_rad = M_PI;
  bool has_origin = false;                 // else the first GPS fix is the origin
  double origin_lat_deg = 0, origin_lon_deg = 0, origin_alt_m = 0;
};

struct SensorCounts {
  uint64_t fused = 0;
  uint64_t rejected = 0;  // by the innovation gate
  uint64_t forced = 0;    // fused after reject_timeout_s of rejections without a break
  uint64_t rejecting_since_us = 0;  // first rejection of the current run; 0 = none
};

struct PoseEkfStats {
  SensorCounts gps, gps_speed, gps_track, odo_speed, odo_yaw_rate;
  uint64_t imu_samples = 0;
  uint64_t stale_refused = 0;
  uint64_t gps_no_fix = 0;
  uint64_t relocalised = 0;  // position jumps taken from the GPS (a carry)
};

constexpr int kMaxJumpFixes = 64;  // the jump test's ring (3 s of a 20 Hz receiver)

// Reads the [pose] keys (names as the fields above; origin_lat_deg/origin_lon_deg/origin_alt_m
// set has_origin).
// @retval kOk, kBadFormat, kInvalidArgument
Status read_pose_ekf_params(Config* cfg, PoseEkfParams* out, Error* err);

class PoseEkf {
 public:
  static constexpr uint64_t kMaxLagUs = 200000;
  static constexpr uint64_t kMaxStepUs = 20000;

  // @retval kOk, kInvalidArgument (a parameter out of range, a bad origin)
  Status init(const PoseEkfParams& params, Error* err);

  // Each returns kOk when fused, kNoData when the gate rejected it (or a GPS message had no fix),
  // kInvalidArgument for a non-finite or out-of-range value or a message older than kMaxLagUs
  // (nothing is changed then).
  Status add_imu(const msg::ImuSample& imu, Error* err);
  Status add_odometry(const msg::WheelOdometry& odo, Error* err);
  Status add_gps(const msg::GpsFix& fix, Error* err);
  // Predicts to now_us (call before reading the pose for a frame). Earlier times are ignored.
  void predict_to(uint64_t now_us);
  // Sets the heading (sigma_rad) and forgets what it knew of it, keeping the position: for a
  // caller that knows the heading went wrong (the filter's left the compass).
  void set_heading(double yaw_rad, double sigma_rad);

  msg::Pose2D pose() const;
  const StateVector& state() const { return s_; }
  const StateMatrix& covariance() const { return P_; }
  bool has_fix() const { return has_fix_; }
  bool yaw_known() const { return yaw_known_; }
  const LocalTangentPlane& plane() const { return plane_; }
  const PoseEkfStats& stats() const { return stats_; }
  // The last relocalisation's jump (east, north m): where the fixes put the robot against where
  // the filter had it before the jump test's window (so including what the filter had already
  // taken of it).
  double last_jump_e_m() const { return last_jump_(0); }
  double last_jump_n_m() const { return last_jump_(1); }
  uint64_t t_us() const { return t_us_; }

 private:
  void propagate(double dt_s);
  // Brings the filter to t_us; false (and counted) when t_us is too old.
  bool advance(uint64_t t_us, Error* err, const char* what);
  // False (and counted) when t_us is more than kMaxLagUs older than the filter.
  bool fresh(uint64_t t_us, Error* err, const char* what);
  // Scalar update z - h with Jacobian row H; gated; returns kOk or kNoData.
  Status update1(double innovation, const Eigen::Matrix<double, 1, kStateDim>& H, double r, SensorCounts* c,
                 int inflate_index, Error* err, const char* what);
  // Gate bookkeeping: true when the rejection stands, false when the sensor has been rejected for
  // reject_timeout_s and must be fused (forced).
  bool reject_stands(SensorCounts* c);
  void joseph(const Eigen::Matrix<double, kStateDim, 1>& K, const Eigen::Matrix<double, 1, kStateDim>& H, double r);
  // Records one fix's innovation y (variance s2 per axis) and the correction c it made; moves the
  // position when the window's mean says the robot jumped. True when it did.
  bool test_for_jump(uint64_t t_us, const Eigen::Vector2d& y, double s2, const Eigen::Vector2d& c);

  PoseEkfParams p_;
  StateVector s_ = StateVector::Zero();
  StateMatrix P_ = StateMatrix::Zero();
  uint64_t t_us_ = 0;
  bool started_ = false;
  bool has_fix_ = false;
  bool yaw_known_ = false;
  bool have_gyro_ = false;
  double gyro_z_radps_ = 0;
  double wheel_yaw_rate_radps_ = 0;
  double yaw_anchor_e_m_ = 0;  // the first fix, for a heading from the track when there is no course
  double yaw_anchor_n_m_ = 0;
  // The jump test's window: a ring of the fixes of the last gps_jump_window_s, oldest at
  // jump_first_.
  struct JumpFix {
    uint64_t t_us;
    Eigen::Vector2d y, c;  // innovation, the correction it made
    double s2;             // innovation variance per axis
  };
  JumpFix jump_[kMaxJumpFixes];
  Eigen::Vector2d last_jump_ = Eigen::Vector2d::Zero();
  int jump_count_ = 0, jump_first_ = 0;
  double jump_e_[kMaxJumpFixes], jump_n_[kMaxJumpFixes];  // scratch for the medians
  LocalTangentPlane plane_;
  PoseEkfStats stats_;
};

}  // namespace lagr::pose
