// The driving loop on the simulated platform, lockstep: a short run reaches a close goal; two runs
// of the same scenario are identical (hash of every command and pose); a lost camera stops the
// robot; once running, frames of the whole loop (short and long range) allocate nothing.
#include "control/driving_loop.h"

#include <cmath>
#include <cstdio>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "app/sim_vehicle_io.h"
#include "control/supervisor_gate.h"
#include <cstring>
#include "platform/sim/sim_platform.h"
#include "test/support/alloc_counter.h"
#include "test/support/lane_course.h"
#include "test/support/sim_mission.h"
#include "test/support/test_util.h"

namespace lagr::control {
namespace {

// Open short grass, a wide dirt lane, the goal 8 m ahead of the start.
std::string course_file() {
  const std::string dir = testing::scratch_dir("driving_loop");
  const std::string path = dir + "/close-goal.course";
  EXPECT_TRUE(testing::write_file(path, testing::lane_course_text("close-goal", 8)));
  return path;
}

// A head that works until t_fail_us, then reports the device gone.
class FailingCamera : public platform::StereoCamera {
 public:
  FailingCamera(platform::StereoCamera* inner, platform::Clock* clock, uint64_t t_fail_us)
      : inner_(inner), clock_(clock), t_fail_us_(t_fail_us) {}
  Status grab(uint64_t timeout_us, platform::StereoFrame* out, Error* err) override {
    if (clock_->now_us() >= t_fail_us_) {
      clock_->sleep_until_us(clock_->now_us() + 10000);  // a dead device still takes time to say so
      return fail(err, Status::kDeviceLost, "%s: ENODEV (unplugged)", inner_->name());
    }
    return inner_->grab(timeout_us, out, err);
  }
  const char* name() const override { return inner_->name(); }

 private:
  platform::StereoCamera* inner_;
  platform::Clock* clock_;
  uint64_t t_fail_us_;
};

// From shift_from_us on, moves every GPS fix shift_east_m east: to the loop, the robot was carried
// that far with its wheels still.
class ShiftingIo : public VehicleIo {
 public:
  explicit ShiftingIo(VehicleIo* inner) : inner_(inner) {}
  Status poll(uint64_t now_us, SensorBatch* out, Error* err) override {
    const Status s = inner_->poll(now_us, out, err);
    if (shift_from_us != 0 && now_us >= shift_from_us)
      for (int i = 0; i < out->gps_count; ++i)
        out->gps[i].lon_deg += shift_east_m / (111320.0 * std::cos(out->gps[i].lat_deg * M_PI / 180));
    return s;
  }
  Status send(const msg::WheelCommand& cmd, Error* err) override { return inner_->send(cmd, err); }
  const char* name() const override { return "shifting"; }
  uint64_t shift_from_us = 0;
  double shift_east_m = 0;

 private:
  VehicleIo* inner_;
};

struct Rig {
  std::unique_ptr<sim::SimPlatform> sp{new sim::SimPlatform};
  std::unique_ptr<app::SimVehicleIo> io;
  std::unique_ptr<ShiftingIo> shifting;
  bool carry_keeps_map = true;
  std::unique_ptr<DrivingLoop> loop{new DrivingLoop};
  std::unique_ptr<FailingCamera> failing[2];
  SupervisorGate gate{loop_safety_params(true)};  // the drivers' safety supervisor has the last word

  // t_fail_us: when both heads fail (0: never).
  Status init(const std::string& course, bool long_range, uint64_t t_fail_us, Error* err) {
    sim::SimPlatformConfig cfg;
    cfg.course = course.c_str();
    // A quiet GPS: these tests are about the loop, and the operator's 2 m goal radius is within
    // the default receiver's 1-3.5 m error.
    cfg.robot.gps.walk_sigma_m = 0.2f;
    cfg.robot.gps.white_sigma_m = 0.1f;
    cfg.robot.gps.dropout_every_s = 1e6f;
    Status s = sp->init(cfg, err);
    if (s != Status::kOk) return s;
    io.reset(new app::SimVehicleIo(&sp->robot()));
    LoopDevices dev;
    dev.clock = sp->platform().clock;
    dev.head_count = 2;
    for (int i = 0; i < 2; ++i) {
      dev.heads[i] = sp->platform().heads[i];
      if (t_fail_us != 0) {
        failing[i].reset(new FailingCamera(dev.heads[i], dev.clock, t_fail_us));
        dev.heads[i] = failing[i].get();
      }
      dev.calib[i] = sp->head(i).calib();
    }
    shifting.reset(new ShiftingIo(io.get()));
    dev.io = shifting.get();
    dev.gate = &gate;
    DrivingLoopParams p;
    p.long_range = long_range;
    p.carry_keeps_map = carry_keeps_map;
    return testing::init_loop_on_course(sp.get(), p, dev, nullptr, loop.get(), err);
  }
};

uint64_t mix(uint64_t h, double v) {
  uint64_t bits;
  std::memcpy(&bits, &v, sizeof bits);
  return (h ^ bits) * 0x100000001b3ULL;
}

TEST(DrivingLoop, AShortRunReachesACloseGoal) {
  LAGR_SKIP_UNDER_EMULATION();
  Rig rig;
  Error err;
  ASSERT_EQ(rig.init(course_file(), true, 0, &err), Status::kOk) << err.message;
  CycleReport r;
  for (int k = 0; k < 300 && !rig.sp->robot().stats().reached_goal; ++k) ASSERT_EQ(rig.loop->step(&r, &err), Status::kOk) << err.message;
  const sim::RunStats& st = rig.sp->robot().stats();
  printf("close goal: reached=%d in %.1f s, %.1f m driven, %d interventions, %llu long-range frames\n",
         st.reached_goal, st.goal_time_us * 1e-6, st.distance_m, st.interventions,
         static_cast<unsigned long long>(rig.loop->long_range_frames()));
  EXPECT_TRUE(st.reached_goal);
  EXPECT_EQ(st.interventions, 0);
  EXPECT_LT(st.goal_time_us * 1e-6, 20.0);
  EXPECT_GT(rig.loop->long_range_frames(), 5u);
}

// The heads take turns at the long-range frame: at 2 Hz on 20 pairs a second every due frame
// used to be head 0's, so the right head's view never reached the map.
TEST(DrivingLoop, LongRangeFramesTakeTheHeadsInTurn) {
  LAGR_SKIP_UNDER_EMULATION();
  Rig rig;
  Error err;
  ASSERT_EQ(rig.init(course_file(), true, 0, &err), Status::kOk) << err.message;
  CycleReport r;
  int by_head[2] = {0, 0}, last = -1, repeats = 0;
  for (int k = 0; k < 120; ++k) {
    ASSERT_EQ(rig.loop->step(&r, &err), Status::kOk) << err.message;
    if (!r.long_range_ran) continue;
    ASSERT_GE(r.long_range.head, 0);
    ASSERT_LT(r.long_range.head, 2);
    ++by_head[r.long_range.head];
    repeats += r.long_range.head == last;
    last = r.long_range.head;
  }
  printf("long-range frames: head 0 %d, head 1 %d, %d repeats\n", by_head[0], by_head[1], repeats);
  EXPECT_GE(by_head[0], 2);
  EXPECT_GE(by_head[1], 2);
  EXPECT_EQ(repeats, 0);
  // The stage's one supervisor holds the last frame's camera.
  EXPECT_EQ(rig.loop->long_range().supervisor_head(), last);
}

// The GPS says the robot jumped 4 m west at t = 3 s (under the offset's 2.5 m a cycle only once the
// filter takes it at once). Returns the cycles that reported a carry; *jump_m the local pose's
// move in the carry's cycle, *carry_m what the loop said.
int carries_after_a_shift(bool keeps_map, double* jump_m, float* carry_m) {
  Rig rig;
  rig.carry_keeps_map = keeps_map;
  Error err;
  EXPECT_EQ(rig.init(course_file(), true, 0, &err), Status::kOk) << err.message;
  rig.shifting->shift_from_us = 3000000;
  rig.shifting->shift_east_m = -4.0;
  CycleReport r;
  msg::Pose2D last;
  int carries = 0;
  *jump_m = 0;
  for (int k = 0; k < 1000 && r.t_us < 10000000; ++k) {  // 10 s
    EXPECT_EQ(rig.loop->step(&r, &err), Status::kOk) << err.message;
    if (r.carried) {
      ++carries;
      *jump_m = std::hypot(r.pose_local.x_m - last.x_m, r.pose_local.y_m - last.y_m);
      *carry_m = r.carry_m;
    }
    last = r.pose_local;
  }
  return carries;
}

TEST(DrivingLoop, ACarryMovesTheRobotInItsMapOnce) {
  LAGR_SKIP_UNDER_EMULATION();
  double jump = 0, jump_clearing = 0;
  float carry = 0, carry_clearing = 0;
  const int n = carries_after_a_shift(true, &jump, &carry);
  const int n_clearing = carries_after_a_shift(false, &jump_clearing, &carry_clearing);
  printf("GPS jumped 4 m: keeping the map, %d carry of %.1f m, the local pose moved %.2f m; clearing it, %d carry, "
         "moved %.2f m\n",
         n, carry, jump, n_clearing, jump_clearing);
  EXPECT_EQ(n, 1);
  EXPECT_NEAR(carry, 4.0, 1.0);
  EXPECT_NEAR(jump, carry, 0.3);  // the robot moved in the odometry frame as in the world
  EXPECT_EQ(n_clearing, 1);
  EXPECT_LT(jump_clearing, 0.3);  // the odometry frame never jumps; the maps were cleared instead
}

uint64_t run_hash(const std::string& course, int cycles) {
  Rig rig;
  Error err;
  EXPECT_EQ(rig.init(course, true, 0, &err), Status::kOk) << err.message;
  uint64_t h = 0xcbf29ce484222325ULL;
  CycleReport r;
  for (int k = 0; k < cycles; ++k) {
    EXPECT_EQ(rig.loop->step(&r, &err), Status::kOk) << err.message;
    h = mix(h, r.sent.left_mps);
    h = mix(h, r.sent.right_mps);
    h = mix(h, r.pose_local.x_m);
    h = mix(h, r.pose_local.yaw_rad);
    h = mix(h, static_cast<double>(r.plan.index));
    h = mix(h, rig.sp->robot().truth().x_m);
    h = mix(h, rig.sp->robot().truth().y_m);
  }
  return h;
}

TEST(DrivingLoop, TwoRunsOfTheSameScenarioAreIdentical) {
  LAGR_SKIP_UNDER_EMULATION();
  const std::string course = course_file();
  const uint64_t a = run_hash(course, 40);
  const uint64_t b = run_hash(course, 40);
  printf("run hash %016llx %016llx\n", static_cast<unsigned long long>(a), static_cast<unsigned long long>(b));
  EXPECT_EQ(a, b);
}

TEST(DrivingLoop, ALostCameraStopsTheRobot) {
  LAGR_SKIP_UNDER_EMULATION();
  Rig rig;
  Error err;
  const uint64_t t_fail_us = 4000000;
  ASSERT_EQ(rig.init(course_file(), false, t_fail_us, &err), Status::kOk) << err.message;
  CycleReport r;
  float speed_before = 0;
  uint64_t stopped_at_us = 0;
  bool failed = false;
  for (int k = 0; k < 200 && rig.sp->robot().now_us() < t_fail_us + 3000000; ++k) {
    ASSERT_EQ(rig.loop->step(&r, &err), Status::kOk) << err.message;
    if (r.grab_status == Status::kDeviceLost) failed = true;
    if (!failed) speed_before = std::max(speed_before, rig.sp->robot().truth().speed_mps);
    if (failed) {
      EXPECT_EQ(r.sent.left_mps, 0.0f) << "t " << r.t_us;
      EXPECT_EQ(r.sent.right_mps, 0.0f) << "t " << r.t_us;
      EXPECT_TRUE(r.gate_stopped);
      if (stopped_at_us == 0 && std::fabs(rig.sp->robot().truth().speed_mps) < 0.02f) stopped_at_us = r.t_us;
    }
  }
  EXPECT_TRUE(failed);
  EXPECT_GT(speed_before, 0.5f);  // it was driving
  ASSERT_NE(stopped_at_us, 0u);
  EXPECT_LT(stopped_at_us - t_fail_us, 2000000u);  // braking from ~1 m/s at 1 m/s^2
  EXPECT_LT(std::fabs(rig.sp->robot().truth().speed_mps), 0.02f);
}

TEST(DrivingLoop, FramesOfTheWholeLoopAllocateNothingOnceRunning) {
  LAGR_SKIP_UNDER_EMULATION();
  Rig rig;
  Error err;
  ASSERT_EQ(rig.init(course_file(), true, 0, &err), Status::kOk) << err.message;
  CycleReport r;
  for (int k = 0; k < 12; ++k) ASSERT_EQ(rig.loop->step(&r, &err), Status::kOk);
  const uint64_t lr0 = rig.loop->long_range_frames();
  testing::AllocCounter count;
  for (int k = 0; k < 20; ++k) rig.loop->step(&r, &err);
  const uint64_t allocations = count.allocations();
  EXPECT_EQ(allocations, 0u);
  EXPECT_GE(rig.loop->long_range_frames() - lr0, 2u);  // long-range frames were among them
}

}  // namespace
}  // namespace lagr::control
