// The threaded robot loop recorded and replayed bit for bit. Live: the loop on the simulated
// devices with its long range in the worker thread and a slow far field (each frame holds the
// worker 300 ms of the loop's platform time, plus wall time), so due frames are skipped busy and
// results are adopted at cycles that thread timing chose; RunRecorder records it, the schedule
// included (app/long_range_schedule_log.h). Replay: a second loop on the replay seams with the
// ReplayLongRangeSchedule (no worker thread: frames run inline, results adopted where the log
// says) sends every command and reaches every map hash bit for bit, and skips, hands and adopts
// on the same cycles as the live loop. A map hash or a schedule record tampered in the log (with
// a valid CRC) is a mismatch. Nothing here asserts on wall time.
#include <time.h>

#include <atomic>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "app/logged_vehicle_io.h"
#include "app/long_range_schedule_log.h"
#include "app/run_log.h"
#include "app/sim_vehicle_io.h"
#include "control/driving_loop.h"
#include "control/supervisor_gate.h"
#include "log/log_format.h"
#include "log/log_payloads.h"
#include "log/log_reader.h"
#include "log/log_streams.h"
#include "map/polar_geometry.h"
#include "platform/replay/replay_devices.h"
#include "platform/replay/replay_source.h"
#include "platform/sim/sim_platform.h"
#include "test/support/lane_course.h"
#include "test/support/sim_mission.h"
#include "test/support/test_util.h"

namespace lagr::app {
namespace {

constexpr uint64_t kHoldUs = 300000;
constexpr int kCycles = 45;

// Writes no points; live, holds each frame until the loop's platform time is kHoldUs past it
// (and sleeps a little wall time, so where the result lands is the threads' doing).
class SlowFarField : public control::FarFieldClassifier {
 public:
  const char* name() const override { return "slow"; }
  Status process(int, ConstImageU8, const stereo::StereoSupervisor&, uint64_t frame_us, map::EnergyPoint*, int,
                 int* count, control::FarFieldStats*, Error*) override {
    if (!released.load(std::memory_order_acquire)) {
      timespec ts{0, 20L * 1000 * 1000};
      nanosleep(&ts, nullptr);
    }
    while (!released.load(std::memory_order_acquire) && loop_now_us.load(std::memory_order_acquire) < frame_us + kHoldUs) {
      timespec tick{0, 2L * 1000 * 1000};
      nanosleep(&tick, nullptr);
    }
    *count = 0;
    return Status::kOk;
  }
  std::atomic<uint64_t> loop_now_us{0};
  std::atomic<bool> released{false};
};

// What one cycle did with the long range.
struct CycleTrace {
  uint64_t t_us = 0;
  bool ran = false, skipped = false, published = false, field = false;
  float left_mps = 0, right_mps = 0;
  bool operator==(const CycleTrace& o) const {
    return t_us == o.t_us && ran == o.ran && skipped == o.skipped && published == o.published && field == o.field &&
           std::memcmp(&left_mps, &o.left_mps, sizeof left_mps) == 0 &&
           std::memcmp(&right_mps, &o.right_mps, sizeof right_mps) == 0;
  }
};
CycleTrace trace_of(const control::CycleReport& r) {
  CycleTrace t;
  t.t_us = r.t_us;
  t.ran = r.long_range_ran;
  t.skipped = r.long_range_skipped;
  t.published = r.long_range_published;
  t.field = r.long_range_field;
  t.left_mps = r.sent.left_mps;
  t.right_mps = r.sent.right_mps;
  return t;
}

control::DrivingLoopParams loop_params(const sim::Course& c) {
  control::DrivingLoopParams p;
  p.long_range = true;
  p.threaded_long_range = true;
  p.long_range_hz = 10.0;  // due every cycle: the worker, held 300 ms, must skip
  testing::set_course_origin(c, &p.ekf);
  return p;
}

struct Recorded {
  std::string log_path;
  std::vector<CycleTrace> trace;
  control::DrivingLoopParams p;
  control::LoopDevices calib;  // head count and calibrations only
  double goal_lat = 0, goal_lon = 0;
  uint64_t skipped_busy = 0, results = 0;
};

// The live run, recorded into a fresh folder.
void record_live(const std::string& name, Recorded* out) {
  const std::string dir = testing::scratch_dir(name);
  const std::string course = dir + "/threaded.course";
  ASSERT_TRUE(testing::write_file(course, testing::lane_course_text("threaded", 15)));
  std::unique_ptr<sim::SimPlatform> sp(new sim::SimPlatform);
  sim::SimPlatformConfig cfg;
  cfg.course = course.c_str();
  cfg.robot.gps.walk_sigma_m = 0.2f;
  cfg.robot.gps.white_sigma_m = 0.1f;
  cfg.robot.gps.dropout_every_s = 1e6f;
  Error err;
  ASSERT_EQ(sp->init(cfg, &err), Status::kOk) << err.message;
  SimVehicleIo io(&sp->robot());
  control::LoopDevices dev;
  dev.clock = sp->platform().clock;
  dev.head_count = 2;
  for (int i = 0; i < 2; ++i) {
    dev.heads[i] = sp->platform().heads[i];
    dev.calib[i] = sp->head(i).calib();
  }
  dev.io = &io;
  control::SupervisorGate gate(control::loop_safety_params(true));
  dev.gate = &gate;
  out->p = loop_params(sp->world().course());
  out->calib = dev;
  const sim::Course& c = sp->world().course();
  sp->robot().local_frame().to_geodetic(c.goal_x_m, c.goal_y_m, &out->goal_lat, &out->goal_lon);
  RunConfigText config;
  config.add("platform", "test");
  add_loop_config(out->p, dev, out->goal_lat, out->goal_lon, &config);
  RunLogSettings settings;
  settings.sync = logfmt::SyncPolicy::kNone;
  std::unique_ptr<RunRecorder> rec(new RunRecorder);
  ASSERT_EQ(rec->open((dir + "/log").c_str(), config, settings, &dev, &err), Status::kOk) << err.message;
  ASSERT_NE(dev.schedule, nullptr);
  SlowFarField slow;
  map::PolarGeometry g;
  ASSERT_EQ(map::make_polar_geometry(map::PolarGeometryParams(), &g, &err), Status::kOk);
  std::unique_ptr<control::DrivingLoop> loop(new control::DrivingLoop);
  ASSERT_EQ(loop->init(out->p, dev, g, out->goal_lat, out->goal_lon, &slow, &err), Status::kOk) << err.message;
  control::CycleReport r;
  for (int k = 0; k < kCycles; ++k) {
    ASSERT_EQ(loop->step(&r, &err), Status::kOk) << err.message;
    rec->after_step(*loop, r);
    slow.loop_now_us.store(r.t_us, std::memory_order_release);
    out->trace.push_back(trace_of(r));
  }
  slow.released.store(true, std::memory_order_release);
  loop->stop();
  const control::LongRangeRunStats st = loop->long_range_stats();
  out->skipped_busy = st.skipped_busy;
  out->results = st.results;
  ASSERT_EQ(rec->close(&err), Status::kOk) << err.message;
  out->log_path = rec->file().path();
}

struct Replayed {
  std::vector<CycleTrace> trace;
  replay::OutputCheck outputs;
  bool diverged = false;
  std::string stop_reason;
};

// The replay of `bytes` (a log) in this process, as `lagr replay` rebuilds it.
void replay_log(const Recorded& live, const std::string& bytes, Replayed* out) {
  static replay::ReplaySource src;
  src = replay::ReplaySource();
  Error err;
  ASSERT_EQ(src.open(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size(), "test log", &err), Status::kOk)
      << err.message;
  replay::ReplayClock clock(&src);
  replay::ReplayStereoCamera head0(&src, 0), head1(&src, 1);
  ReplayVehicleIo io(&src);
  ReplayLongRangeSchedule schedule(&src);
  control::LoopDevices dev = live.calib;
  dev.clock = &clock;
  dev.io = &io;
  dev.heads[0] = &head0;
  dev.heads[1] = &head1;
  for (int i = 0; i < 2; ++i)
    ASSERT_EQ((i == 0 ? head0 : head1).init(dev.calib[i].width_px, dev.calib[i].height_px, &err), Status::kOk);
  control::SupervisorGate gate(control::loop_safety_params(true));
  dev.gate = &gate;
  dev.schedule = &schedule;
  SlowFarField far;
  far.released.store(true);
  map::PolarGeometry g;
  ASSERT_EQ(map::make_polar_geometry(map::PolarGeometryParams(), &g, &err), Status::kOk);
  std::unique_ptr<control::DrivingLoop> loop(new control::DrivingLoop);
  ASSERT_EQ(loop->init(live.p, dev, g, live.goal_lat, live.goal_lon, &far, &err), Status::kOk) << err.message;
  control::CycleReport r;
  while (!src.exhausted()) {
    if (loop->step(&r, &err) != Status::kOk) break;
    if (src.ended() || src.diverged()) break;
    out->trace.push_back(trace_of(r));
  }
  out->outputs = src.outputs();
  out->diverged = src.diverged();
  out->stop_reason = src.stop_reason();
}

std::vector<logfmt::RecordView> records(const std::string& bytes) {
  std::vector<logfmt::RecordView> all;
  logfmt::LogReader reader(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  logfmt::RecordView r;
  logfmt::LogDamage d;
  while (reader.next(&r, &d) == logfmt::ReadEvent::kRecord) all.push_back(r);
  return all;
}

// Re-frames record `r` of `bytes` after its payload was changed in place.
void reframe(std::string* bytes, const logfmt::RecordView& r) {
  uint8_t* rec = reinterpret_cast<uint8_t*>(&(*bytes)[r.offset]);
  logfmt::encode_header(r.header.stream, r.header.t_us, rec + logfmt::kHeaderBytes, r.header.payload_bytes, rec);
}

class ThreadedReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (testing::under_emulation()) return;
    live_ = new Recorded;
    record_live("threaded_replay", live_);
  }
  static Recorded* live_;
};
Recorded* ThreadedReplayTest::live_ = nullptr;

TEST_F(ThreadedReplayTest, ReplaysCommandsMapHashesAndTheScheduleBitForBit) {
  LAGR_SKIP_UNDER_EMULATION();
  ASSERT_FALSE(live_->log_path.empty());
  const std::string bytes = testing::read_file(live_->log_path);
  uint64_t commands = 0, hashes = 0, handed = 0, adopted = 0;
  for (const logfmt::RecordView& r : records(bytes)) {
    if (r.header.stream == logfmt::kWheelCommand) ++commands;
    if (r.header.stream == logfmt::kMapHash) ++hashes;
    if (r.header.stream != logfmt::kLongRangeSchedule) continue;
    logfmt::ScheduleRecord s;
    ASSERT_TRUE(logfmt::decode_schedule(r.payload, r.header.payload_bytes, &s));
    ++(s.event == logfmt::ScheduleEvent::kHanded ? handed : adopted);
  }
  printf("live threaded run: %d cycles, skipped_busy=%llu results=%llu; log: %llu commands, %llu map hashes, "
         "%llu handed, %llu adopted\n",
         kCycles, static_cast<unsigned long long>(live_->skipped_busy),
         static_cast<unsigned long long>(live_->results), static_cast<unsigned long long>(commands),
         static_cast<unsigned long long>(hashes), static_cast<unsigned long long>(handed),
         static_cast<unsigned long long>(adopted));
  EXPECT_EQ(commands, static_cast<uint64_t>(kCycles));
  EXPECT_GT(live_->skipped_busy, 0u);  // the worker was busy when frames came due
  EXPECT_GE(adopted, 2u);
  EXPECT_EQ(hashes, adopted);          // one map hash per adopted frame
  EXPECT_EQ(adopted, live_->results);

  Replayed rp;
  replay_log(*live_, bytes, &rp);
  EXPECT_FALSE(rp.diverged);
  EXPECT_EQ(rp.outputs.compared_by_stream[logfmt::kWheelCommand], commands);
  EXPECT_EQ(rp.outputs.compared_by_stream[logfmt::kMapHash], hashes);
  EXPECT_EQ(rp.outputs.compared_by_stream[logfmt::kLongRangeSchedule], handed + adopted);
  EXPECT_EQ(rp.outputs.mismatched, 0u) << rp.outputs.first_mismatch;
  // Cycle by cycle: the same skips, handoffs, adoptions and commands as live.
  ASSERT_EQ(rp.trace.size(), live_->trace.size());
  for (size_t k = 0; k < rp.trace.size(); ++k) EXPECT_TRUE(rp.trace[k] == live_->trace[k]) << "cycle " << k;
}

TEST_F(ThreadedReplayTest, ATamperedMapHashOrScheduleRecordIsAMismatch) {
  LAGR_SKIP_UNDER_EMULATION();
  ASSERT_FALSE(live_->log_path.empty());
  const std::string original = testing::read_file(live_->log_path);
  // The second map hash gets one bit flipped in its map hash (the CRC re-made).
  {
    std::string bytes = original;
    int seen = 0;
    for (const logfmt::RecordView& r : records(bytes)) {
      if (r.header.stream != logfmt::kMapHash || ++seen != 2) continue;
      bytes[r.offset + logfmt::kHeaderBytes + 8] ^= 0x01;
      reframe(&bytes, r);
    }
    ASSERT_GE(seen, 2);
    Replayed rp;
    replay_log(*live_, bytes, &rp);
    EXPECT_EQ(rp.outputs.mismatched_by_stream[logfmt::kMapHash], 1u);
    EXPECT_EQ(rp.outputs.mismatched, 1u) << rp.outputs.first_mismatch;
  }
  // The second adoption claims another frame's report, one the replay has no result of: it cannot
  // adopt there, and says where it parted from the log.
  {
    std::string bytes = original;
    int seen = 0;
    for (const logfmt::RecordView& r : records(bytes)) {
      if (r.header.stream != logfmt::kLongRangeSchedule) continue;
      logfmt::ScheduleRecord s;
      ASSERT_TRUE(logfmt::decode_schedule(r.payload, r.header.payload_bytes, &s));
      if (s.event != logfmt::ScheduleEvent::kAdopted || ++seen != 2) continue;
      bytes[r.offset + logfmt::kHeaderBytes + 1] ^= 0x40;  // the frame number's low byte
      reframe(&bytes, r);
    }
    ASSERT_GE(seen, 2);
    Replayed rp;
    replay_log(*live_, bytes, &rp);
    EXPECT_TRUE(rp.diverged || rp.outputs.mismatched_by_stream[logfmt::kLongRangeSchedule] >= 1u);
    EXPECT_NE(rp.stop_reason.find("long_range_schedule"), std::string::npos) << rp.stop_reason;
  }
}

}  // namespace
}  // namespace lagr::app
