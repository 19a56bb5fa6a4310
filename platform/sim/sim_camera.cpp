#include "platform/sim/sim_camera.h"

#include <cstdio>

#include "platform/sim/lagr_heads.h"

namespace lagr::sim {

Status SimStereoCamera::init(SimRobot* robot, SimClock* clock, int head, uint64_t period_us, uint64_t phase_us,
                             Error* err, RenderScratch* scratch) {
  if (head < 0 || head >= kLagrHeads) return fail(err, Status::kInvalidArgument, "sim camera: no head %d (0 or 1)", head);
  if (period_us < 1000 || phase_us >= period_us) {
    return fail(err, Status::kInvalidArgument, "sim camera %d: period %llu us / phase %llu us out of range", head,
                static_cast<unsigned long long>(period_us), static_cast<unsigned long long>(phase_us));
  }
  robot_ = robot;
  clock_ = clock;
  head_ = head;
  period_us_ = period_us;
  snprintf(name_, sizeof name_, "sim-head%d", head);
  calib_ = lagr_head_calib(head, robot->world().course().camera_roll_deg);
  Status s = model_.init(calib_, err);
  if (s != Status::kOk) return s;
  if ((s = renderer_.init(&robot->world(), calib_, err, scratch)) != Status::kOk) return s;
  renderer_.set_noise_seed(static_cast<uint32_t>(robot->seed() ^ (robot->seed() >> 32)));
  // Two cores render a pair in about one eye's time; the frames are the same bytes.
  if ((s = renderer_.set_parallel_eyes(true, err)) != Status::kOk) return s;
  // The first exposure: the first period boundary plus phase not before now.
  const uint64_t now = robot->now_us();
  next_us_ = now - now % period_us + phase_us;
  if (next_us_ < now) next_us_ += period_us;
  sequence_ = 0;
  return Status::kOk;
}

Status SimStereoCamera::grab(uint64_t timeout_us, platform::StereoFrame* out, Error* err) {
  const uint64_t now = clock_->now_us();
  while (next_us_ < now) next_us_ += period_us_;  // frames nobody waited for are dropped
  if (next_us_ > now + timeout_us) {
    clock_->sleep_until_us(now + timeout_us);
    return fail(err, Status::kTimeout, "%s: no frame within %llu us", name_, static_cast<unsigned long long>(timeout_us));
  }
  clock_->sleep_until_us(next_us_);
  const Eigen::Isometry3d T_wv = robot_->T_world_from_vehicle();
  RenderedPair pair;
  // Frame number for the sensor noise: distinct for every frame of either head.
  const uint32_t frame = sequence_ * kLagrHeads + static_cast<uint32_t>(head_);
  Status s = renderer_.render(T_wv * model_.T_vehicle_from_camera(), frame, &pair, err);
  if (s != Status::kOk) return s;
  out->t_us = next_us_;
  out->sequence = sequence_++;
  out->left = pair.left;
  out->right = pair.right;
  out->left_jpeg = out->right_jpeg = nullptr;
  out->left_jpeg_bytes = out->right_jpeg_bytes = 0;
  truth_.t_us = next_us_;
  truth_.depth_m = pair.depth_m;
  truth_.classes = pair.classes;
  truth_.T_world_from_vehicle = T_wv;
  next_us_ += period_us_;
  return Status::kOk;
}

}  // namespace lagr::sim
