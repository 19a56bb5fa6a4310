#include "app/long_range_schedule_log.h"

#include "log/log_streams.h"
#include "platform/replay/recording_devices.h"

namespace lagr::app {
namespace {

uint64_t mix_f32(uint64_t h, float v) { return logfmt::fnv1a64(h, &v, sizeof v); }

constexpr size_t kScheduleBytes = 17;  // event:u8 frame:u64 field_frame:u64
constexpr size_t kMapHashBytes = 24;

}  // namespace

uint64_t hash_map_cells(const map::PolarMap& m) {
  uint64_t h = logfmt::kFnvOffset;
  for (int i = 0; i < m.cell_count(); ++i) {
    const map::MapCell& c = m.cell(i);
    h = logfmt::fnv1a64(h, &c.t_us, sizeof c.t_us);
    h = mix_f32(h, c.x_m);
    h = mix_f32(h, c.y_m);
    h = logfmt::fnv1a64(h, c.classifier_q8, sizeof c.classifier_q8);
    h = logfmt::fnv1a64(h, c.stereo_q8, sizeof c.stereo_q8);
  }
  return h;
}

uint64_t hash_cost_to_goal(const plan::CostToGoalResult* f) {
  uint64_t g = logfmt::kFnvOffset;
  if (f != nullptr) {
    g = logfmt::fnv1a64(g, &f->t_us, sizeof f->t_us);
    g = logfmt::fnv1a64(g, f->cost_m, sizeof(float) * static_cast<size_t>(f->cells));
    g = logfmt::fnv1a64(g, f->map_cost, static_cast<size_t>(f->cells));
  }
  return g;
}

logfmt::MapHashRecord adopted_map_hash(const control::DrivingLoop& loop, uint64_t report_frame, uint64_t digest) {
  logfmt::MapHashRecord m;
  m.long_range_frames = report_frame;
  m.map_hash = digest;
  m.cost_to_goal_hash = hash_cost_to_goal(loop.goal_field());
  return m;
}

void RecordingLongRangeSchedule::append_schedule(const logfmt::ScheduleRecord& r, uint64_t t_us) {
  logfmt::ByteSink& sink = log_->begin(logfmt::kLongRangeSchedule, t_us);
  logfmt::encode_schedule(r, &sink);
  Error err;
  if (log_->commit(&err) != Status::kOk) replay::warn_log_failure(*log_, err);
}

void RecordingLongRangeSchedule::handed(uint64_t frame, uint64_t t_us) {
  logfmt::ScheduleRecord r;
  r.event = logfmt::ScheduleEvent::kHanded;
  r.frame = frame;
  append_schedule(r, t_us);
}

void RecordingLongRangeSchedule::adopted(const control::DrivingLoop& loop, uint64_t report_frame,
                                         uint64_t field_frame, uint64_t digest, uint64_t t_us) {
  logfmt::ScheduleRecord r;
  r.event = logfmt::ScheduleEvent::kAdopted;
  r.frame = report_frame;
  r.field_frame = field_frame;
  append_schedule(r, t_us);
  logfmt::ByteSink& sink = log_->begin(logfmt::kMapHash, t_us);
  logfmt::encode_map_hash(adopted_map_hash(loop, report_frame, digest), &sink);
  Error err;
  if (log_->commit(&err) != Status::kOk) replay::warn_log_failure(*log_, err);
}

bool ReplayLongRangeSchedule::next_is(logfmt::ScheduleEvent event, logfmt::ScheduleRecord* out) const {
  logfmt::RecordView r;
  if (!src_->peek(&r) || r.header.stream != logfmt::kLongRangeSchedule) return false;
  logfmt::ScheduleRecord s;
  // A malformed schedule record is not "handed" nor "adopted": the next seam reports the divergence.
  if (!logfmt::decode_schedule(r.payload, r.header.payload_bytes, &s) || s.event != event) return false;
  *out = s;
  return true;
}

bool ReplayLongRangeSchedule::recorded_handed(uint64_t t_us) {
  (void)t_us;
  logfmt::ScheduleRecord s;
  return next_is(logfmt::ScheduleEvent::kHanded, &s);
}

bool ReplayLongRangeSchedule::recorded_adopted(uint64_t t_us, uint64_t* report_frame, uint64_t* field_frame) {
  (void)t_us;
  logfmt::ScheduleRecord s;
  if (!next_is(logfmt::ScheduleEvent::kAdopted, &s)) return false;
  *report_frame = s.frame;
  *field_frame = s.field_frame;
  return true;
}

void ReplayLongRangeSchedule::check_schedule(const logfmt::ScheduleRecord& r, uint64_t t_us) {
  uint8_t payload[kScheduleBytes];
  logfmt::ByteSink sink(payload, sizeof payload);
  logfmt::encode_schedule(r, &sink);
  logfmt::RecordView recorded;
  src_->check_output(logfmt::kLongRangeSchedule, payload, sink.size(), t_us, 0, &recorded);
}

void ReplayLongRangeSchedule::handed(uint64_t frame, uint64_t t_us) {
  logfmt::ScheduleRecord r;
  r.event = logfmt::ScheduleEvent::kHanded;
  r.frame = frame;
  check_schedule(r, t_us);
}

void ReplayLongRangeSchedule::adopted(const control::DrivingLoop& loop, uint64_t report_frame, uint64_t field_frame,
                                      uint64_t digest, uint64_t t_us) {
  logfmt::ScheduleRecord r;
  r.event = logfmt::ScheduleEvent::kAdopted;
  r.frame = report_frame;
  r.field_frame = field_frame;
  check_schedule(r, t_us);
  uint8_t payload[kMapHashBytes];
  logfmt::ByteSink sink(payload, sizeof payload);
  logfmt::encode_map_hash(adopted_map_hash(loop, report_frame, digest), &sink);
  logfmt::RecordView recorded;
  src_->check_output(logfmt::kMapHash, payload, sink.size(), t_us, 0, &recorded);
}

}  // namespace lagr::app
