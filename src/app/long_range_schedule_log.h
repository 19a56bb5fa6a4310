// The threaded loop's long-range schedule in the log (control/driving_loop.h, LongRangeSchedule;
// stream long_range_schedule, src/log/README.md), and its replay.
//
// Live (RecordingLongRangeSchedule): every handoff to the worker is a `handed` record, every
// adoption of a worker result an `adopted` record followed by the map_hash record. In threaded
// mode the map hash is taken per *adopted* frame: the map after that frame, hashed by the worker
// at the end of the frame (frame_digest(), on the worker's thread, reading only its own stage,
// so no race with the next frame), and the cost-to-goal the loop adopted with it, hashed on the
// loop's thread. long_range_frames in that record is the adopted frame's number. Frames that
// were handed but never adopted (a newer result was published before a cycle took the older one,
// or the run ended) leave no map hash.
//
// Replay (ReplayLongRangeSchedule): replays() is true, so the loop runs no worker; a handed
// record where the loop asks means the recorded worker was idle then (else busy: the frame is
// skipped as live), and an adopted record says which frame's report and field the cycle took.
// Both are then checked (handed(), adopted(): the frame numbers and the map hash, byte for byte)
// like any output: a replay that reaches the same point with other frames counts a mismatch.
//
// Thread: the loop's, with the log's one writer or source; frame_digest() as said above.
#pragma once

#include <cstdint>

#include "control/driving_loop.h"
#include "log/log_payloads.h"
#include "log/log_writer.h"
#include "map/polar_map.h"
#include "plan/cost_to_goal.h"
#include "platform/replay/replay_source.h"

namespace lagr::app {

// FNV-1a 64 over every field of every map cell / over the published cost-to-goal (null: none).
uint64_t hash_map_cells(const map::PolarMap& m);
uint64_t hash_cost_to_goal(const plan::CostToGoalResult* f);

class RecordingLongRangeSchedule final : public control::LongRangeSchedule {
 public:
  explicit RecordingLongRangeSchedule(logfmt::LogWriter* log) : log_(log) {}
  void handed(uint64_t frame, uint64_t t_us) override;
  uint64_t frame_digest(const control::LongRangeStage& stage) override { return hash_map_cells(stage.map()); }
  void adopted(const control::DrivingLoop& loop, uint64_t report_frame, uint64_t field_frame, uint64_t digest,
               uint64_t t_us) override;

 private:
  void append_schedule(const logfmt::ScheduleRecord& r, uint64_t t_us);
  logfmt::LogWriter* log_;
};

class ReplayLongRangeSchedule final : public control::LongRangeSchedule {
 public:
  explicit ReplayLongRangeSchedule(replay::ReplaySource* src) : src_(src) {}
  bool replays() const override { return true; }
  bool recorded_handed(uint64_t t_us) override;
  bool recorded_adopted(uint64_t t_us, uint64_t* report_frame, uint64_t* field_frame) override;
  void handed(uint64_t frame, uint64_t t_us) override;
  uint64_t frame_digest(const control::LongRangeStage& stage) override { return hash_map_cells(stage.map()); }
  void adopted(const control::DrivingLoop& loop, uint64_t report_frame, uint64_t field_frame, uint64_t digest,
               uint64_t t_us) override;

 private:
  // The next record, when it is a schedule record of this event.
  bool next_is(logfmt::ScheduleEvent event, logfmt::ScheduleRecord* out) const;
  void check_schedule(const logfmt::ScheduleRecord& r, uint64_t t_us);
  replay::ReplaySource* src_;
};

// The map_hash record of an adopted frame (both homes build it the same way).
logfmt::MapHashRecord adopted_map_hash(const control::DrivingLoop& loop, uint64_t report_frame, uint64_t digest);

}  // namespace lagr::app
