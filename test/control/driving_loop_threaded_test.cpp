// The threaded robot loop (DrivingLoopParams::threaded_long_range) on the simulated devices, with
// a far-field classifier that takes 300 ms of wall time per frame and holds each frame until the
// loop's platform clock has moved 300 ms past the frame: the short-range cycles keep their period
// and every one sends a command; due long-range frames are skipped and counted while the worker
// is busy; the worker's results are still published and steer the planner; stop() joins the
// worker (also while it is busy, and twice); a carry drops the field in use and results come again;
// once running, cycles (the worker's frames included) allocate nothing. Nothing here asserts on wall time: the slow classifier only makes the worker
// slow, the assertions are on counts and on the platform clock.
#include <time.h>

#include <atomic>
#include <cstdio>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "app/sim_vehicle_io.h"
#include "control/driving_loop.h"
#include "control/supervisor_gate.h"
#include "map/polar_geometry.h"
#include "platform/sim/sim_platform.h"
#include "test/support/alloc_counter.h"
#include "test/support/lane_course.h"
#include "test/support/sim_mission.h"
#include "test/support/test_util.h"

namespace lagr::control {
namespace {

std::string course_file() {
  const std::string dir = testing::scratch_dir("driving_loop_threaded");
  const std::string path = dir + "/threaded.course";
  EXPECT_TRUE(testing::write_file(path, testing::lane_course_text("threaded", 15)));
  return path;
}

constexpr long kSlowFrameNs = 300L * 1000 * 1000;
constexpr uint64_t kHoldUs = 300000;
constexpr uint64_t kLongRangePeriodUs = 100000;  // 10 Hz: due at every 100 ms of platform time

// A far field that takes kSlowFrameNs of wall time per frame, and holds it until the test's
// cycles have reached kHoldUs of platform time past the frame (or it is released); it writes no
// points. The sim's clock is the loop's: the test passes each cycle's time in.
class SlowFarField : public FarFieldClassifier {
 public:
  const char* name() const override { return "slow"; }
  Status process(int, ConstImageU8, const stereo::StereoSupervisor&, uint64_t frame_us, map::EnergyPoint*, int,
                 int* count, FarFieldStats*, Error*) override {
    entered.fetch_add(1, std::memory_order_acq_rel);
    timespec ts{0, kSlowFrameNs};
    while (nanosleep(&ts, &ts) != 0) {
    }
    while (!released.load(std::memory_order_acquire) && loop_now_us.load(std::memory_order_acquire) < frame_us + kHoldUs) {
      timespec tick{0, 5L * 1000 * 1000};
      nanosleep(&tick, nullptr);
    }
    *count = 0;
    calls.fetch_add(1, std::memory_order_relaxed);
    return Status::kOk;
  }
  std::atomic<uint64_t> loop_now_us{0};  // the platform time of the test's last finished cycle
  std::atomic<bool> released{false};
  std::atomic<int> entered{0};
  std::atomic<int> calls{0};
};

// Counts the commands the loop sends; from shift_from_us on, moves every GPS fix shift_lat_deg
// north (to the filter, the robot was carried).
class CountingIo : public VehicleIo {
 public:
  explicit CountingIo(VehicleIo* inner) : inner_(inner) {}
  Status poll(uint64_t now_us, SensorBatch* out, Error* err) override {
    const Status s = inner_->poll(now_us, out, err);
    if (shift_from_us != 0 && now_us >= shift_from_us)
      for (int i = 0; i < out->gps_count; ++i) out->gps[i].lat_deg += shift_lat_deg;
    return s;
  }
  Status send(const msg::WheelCommand& cmd, Error* err) override {
    ++sent;
    last_t_us = cmd.t_us;
    return inner_->send(cmd, err);
  }
  const char* name() const override { return inner_->name(); }
  uint64_t sent = 0;
  uint64_t last_t_us = 0;
  uint64_t shift_from_us = 0;
  double shift_lat_deg = 0;

 private:
  VehicleIo* inner_;
};

struct Rig {
  std::unique_ptr<sim::SimPlatform> sp{new sim::SimPlatform};
  std::unique_ptr<app::SimVehicleIo> sim_io;
  std::unique_ptr<CountingIo> io;
  SlowFarField slow;
  SupervisorGate gate{loop_safety_params(true)};
  std::unique_ptr<DrivingLoop> loop{new DrivingLoop};
  DrivingLoopParams p;

  Status init(double long_range_hz, bool slow_far_field, Error* err) {
    sim::SimPlatformConfig cfg;
    const std::string course = course_file();
    cfg.course = course.c_str();
    cfg.robot.gps.walk_sigma_m = 0.2f;
    cfg.robot.gps.white_sigma_m = 0.1f;
    cfg.robot.gps.dropout_every_s = 1e6f;
    Status s = sp->init(cfg, err);
    if (s != Status::kOk) return s;
    sim_io.reset(new app::SimVehicleIo(&sp->robot()));
    io.reset(new CountingIo(sim_io.get()));
    LoopDevices dev;
    dev.clock = sp->platform().clock;
    dev.head_count = 2;
    for (int i = 0; i < 2; ++i) {
      dev.heads[i] = sp->platform().heads[i];
      dev.calib[i] = sp->head(i).calib();
    }
    dev.io = io.get();
    dev.gate = &gate;
    p.long_range = true;
    p.threaded_long_range = true;
    p.long_range_hz = long_range_hz;
    return testing::init_loop_on_course(sp.get(), p, dev, slow_far_field ? &slow : nullptr, loop.get(), err);
  }
  Status step(CycleReport* r, Error* err) {
    const Status s = loop->step(r, err);
    slow.loop_now_us.store(r->t_us, std::memory_order_release);
    return s;
  }
  ~Rig() {
    slow.released.store(true, std::memory_order_release);
    loop.reset();  // joins the worker before the classifier goes
  }
};

TEST(DrivingLoopThreaded, ASlowLongRangeNeverDelaysTheShortRange) {
  LAGR_SKIP_UNDER_EMULATION();
  Rig rig;
  Error err;
  // Due every 100 ms: a worker held 300 ms of platform time per frame must skip.
  ASSERT_EQ(rig.init(1e6 / kLongRangePeriodUs, true, &err), Status::kOk) << err.message;
  const int kCycles = 40;
  CycleReport r;
  uint64_t prev_t_us = 0;
  int frames = 0, handed = 0, skipped = 0, taken = 0, steered = 0, steered_after_taken = 0;
  for (int k = 0; k < kCycles; ++k) {
    ASSERT_EQ(rig.step(&r, &err), Status::kOk) << err.message;
    if (r.frame) ++frames;
    EXPECT_EQ(rig.io->sent, static_cast<uint64_t>(k + 1)) << "cycle " << k << " sent no command";
    EXPECT_EQ(rig.io->last_t_us, r.t_us);
    if (k > 0) {
      // The platform's period: one pair per cycle, nothing waited on the worker.
      EXPECT_LE(r.t_us - prev_t_us, rig.p.short_period_us + rig.p.short_period_us / 10) << "cycle " << k;
    }
    prev_t_us = r.t_us;
    if (r.long_range_ran) ++handed;
    if (r.long_range_skipped) ++skipped;
    if (r.long_range_published) ++taken;
    if (r.long_range_field) ++steered;
    if (r.long_range_field && taken > 0) ++steered_after_taken;
    EXPECT_FALSE(r.long_range_ran && r.long_range_skipped);
  }
  rig.slow.released.store(true, std::memory_order_release);
  rig.loop->stop();
  const LongRangeRunStats st = rig.loop->long_range_stats();
  printf("threaded, slow far field: %d cycles, %d frames, %llu sent; long range: run=%llu skipped_busy=%llu "
         "results=%llu fields=%llu latency median=%.0f ms max=%.0f ms (platform), nice=%d%s; steered %d cycles\n",
         kCycles, frames, static_cast<unsigned long long>(rig.io->sent), static_cast<unsigned long long>(st.frames_run),
         static_cast<unsigned long long>(st.skipped_busy), static_cast<unsigned long long>(st.results),
         static_cast<unsigned long long>(st.fields), st.latency_median_ms, st.latency_max_ms, st.worker_nice,
         st.nice_applied ? "" : " (not applied)", steered);
  EXPECT_EQ(frames, kCycles);
  EXPECT_EQ(rig.io->sent, static_cast<uint64_t>(kCycles));
  EXPECT_GE(handed, 2);
  EXPECT_EQ(st.frames_run, static_cast<uint64_t>(handed));
  // Every frame handed ran, and nothing else did; stop() drops one handed but not yet begun (the
  // last cycle's, when the worker had not woken before the stop).
  EXPECT_LE(rig.slow.calls.load(), handed);
  EXPECT_GE(rig.slow.calls.load(), handed - 1);
  EXPECT_GT(skipped, 0);
  EXPECT_EQ(st.skipped_busy, static_cast<uint64_t>(skipped));
  // A frame holds the worker kHoldUs of platform time: the frames due in it are skipped (the last
  // frame may be cut short by the end). The heads take turns at the long-range frame and a due
  // time on the other head's cycle waits up to half a period for its own, so of the three due
  // times in a hold two or three fall on a cycle that skips, as the worker's wall-clock wake-up
  // sets the phase (one frame of 2 in a run under load: 11 against 12).
  EXPECT_GE(st.skipped_busy, (st.frames_run - 1) * (kHoldUs / kLongRangePeriodUs - 1));
  EXPECT_GE(taken, 1);
  EXPECT_GE(st.fields, 1u);
  EXPECT_GT(steered_after_taken, 0);  // the results were used
  // Taken no sooner than the worker held the frame.
  EXPECT_GE(st.latency_median_ms, kHoldUs * 1e-3);
  EXPECT_EQ(st.samples, static_cast<int>(st.results));
}

TEST(DrivingLoopThreaded, StopJoinsTheWorkerBusyOrIdleAndTwice) {
  LAGR_SKIP_UNDER_EMULATION();
  {
    Rig idle;  // never stepped: the worker waits for its first frame
    Error err;
    ASSERT_EQ(idle.init(2.0, true, &err), Status::kOk) << err.message;
    idle.loop->stop();
    idle.loop->stop();
    EXPECT_EQ(idle.slow.calls.load(), 0);
  }
  Rig rig;
  Error err;
  ASSERT_EQ(rig.init(1e6 / kLongRangePeriodUs, true, &err), Status::kOk) << err.message;
  CycleReport r;
  for (int k = 0; k < 30 && !rig.loop->long_range_busy(); ++k) ASSERT_EQ(rig.step(&r, &err), Status::kOk);
  ASSERT_TRUE(rig.loop->long_range_busy());  // held until released: stop while busy
  while (rig.slow.entered.load(std::memory_order_acquire) == 0) {  // inside the frame, not just handed it
    timespec tick{0, 2L * 1000 * 1000};
    nanosleep(&tick, nullptr);
  }
  rig.slow.released.store(true, std::memory_order_release);
  rig.loop->stop();
  EXPECT_FALSE(rig.loop->long_range_busy());
  EXPECT_EQ(rig.slow.calls.load(), 1);
  rig.loop->stop();
  // After stop the loop still steps (the short range alone); no frame goes to the stopped worker.
  const uint64_t run = rig.loop->long_range_frames();
  for (int k = 0; k < 5; ++k) ASSERT_EQ(rig.step(&r, &err), Status::kOk);
  EXPECT_EQ(rig.loop->long_range_frames(), run);
  EXPECT_EQ(rig.slow.calls.load(), 1);
}

// A carry (the filter jumps 11 m north, the wheels did not move): the field in use is dropped at
// once (it was solved from the old place), and the worker's next results steer the planner again.
TEST(DrivingLoopThreaded, ACarryDropsTheFieldAndTheWorkersNextResultsSteer) {
  LAGR_SKIP_UNDER_EMULATION();
  Rig rig;
  Error err;
  ASSERT_EQ(rig.init(2.0, false, &err), Status::kOk) << err.message;
  CycleReport r;
  int k = 0;
  for (; k < 100 && !r.long_range_field; ++k) ASSERT_EQ(rig.step(&r, &err), Status::kOk);
  ASSERT_TRUE(r.long_range_field) << "no cost-to-goal before the carry";
  rig.io->shift_lat_deg = 1e-4;  // about 11 m
  rig.io->shift_from_us = r.t_us + 1;
  bool carried = false;
  for (int j = 0; j < 200 && !carried; ++j, ++k) {
    ASSERT_EQ(rig.step(&r, &err), Status::kOk);
    carried = r.carried;
  }
  ASSERT_TRUE(carried) << "the filter never jumped";
  const int carry_cycle = k - 1;
  EXPECT_FALSE(r.long_range_field);  // the old field is gone in the carry's own cycle
  EXPECT_EQ(rig.loop->goal_field(), nullptr);
  const LongRangeRunStats at_carry = rig.loop->long_range_stats();
  bool taken = false, steered = false;
  for (int j = 0; j < 100 && !(taken && steered); ++j, ++k) {
    ASSERT_EQ(rig.step(&r, &err), Status::kOk);
    EXPECT_FALSE(r.carried);
    taken = taken || r.long_range_published;
    steered = steered || (taken && r.long_range_field);
  }
  const LongRangeRunStats after = rig.loop->long_range_stats();
  // (The carry's own cycle may already hand the worker a frame, with the reset.)
  printf("carry at cycle %d; after it: %llu frames handed, %llu results of this epoch or before\n", carry_cycle,
         static_cast<unsigned long long>(after.frames_run - at_carry.frames_run),
         static_cast<unsigned long long>(after.results - at_carry.results));
  EXPECT_TRUE(taken);
  EXPECT_TRUE(steered);
}

TEST(DrivingLoopThreaded, CyclesAllocateNothingOnceRunning) {
  LAGR_SKIP_UNDER_EMULATION();
  Rig rig;
  Error err;
  ASSERT_EQ(rig.init(2.0, false, &err), Status::kOk) << err.message;
  CycleReport r;
  for (int k = 0; k < 12; ++k) ASSERT_EQ(rig.step(&r, &err), Status::kOk);
  const LongRangeRunStats before = rig.loop->long_range_stats();
  uint64_t allocations = 0;
  {
    testing::AllocCounter count;  // counts every thread: the worker's frames too
    for (int k = 0; k < 20; ++k) ASSERT_EQ(rig.step(&r, &err), Status::kOk);
    while (rig.loop->long_range_busy()) {  // let the last frame finish inside the count
      timespec tick{0, 2L * 1000 * 1000};
      nanosleep(&tick, nullptr);
    }
    allocations = count.allocations();
  }
  const LongRangeRunStats after = rig.loop->long_range_stats();
  printf("threaded: 20 cycles, %llu long-range frames handed, %llu skipped busy, %llu allocations\n",
         static_cast<unsigned long long>(after.frames_run - before.frames_run),
         static_cast<unsigned long long>(after.skipped_busy - before.skipped_busy),
         static_cast<unsigned long long>(allocations));
  EXPECT_EQ(allocations, 0u);
  EXPECT_GE(after.frames_run - before.frames_run, 1u);
}

}  // namespace
}  // namespace lagr::control
