// Everything that reads a lagr log (src/log, platform/replay): any bytes as a log file.
// Invariants beyond "no crash": the reader accounts for every byte exactly once, in order
// (records and damaged stretches tile the input); every record it returns lies inside the span
// and checks its CRC; at most one torn tail, and it is last; every payload decoder, whatever the
// record's stream claims, either refuses or returns views inside the payload and counts within
// capacity; the summary's records and damage agree with the reader's; the replay source opens
// or refuses with a message, and its walk ends.
#include <cstddef>
#include <cstdint>

#include "app/logged_vehicle_io.h"
#include "log/log_payloads.h"
#include "log/log_reader.h"
#include "log/log_streams.h"
#include "log/log_summary.h"
#include "platform/replay/replay_source.h"
#include "test/fuzz/fuzz_util.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace lagr;
  using namespace lagr::logfmt;
  LogReader reader(data, size);
  RecordView r;
  LogDamage d;
  uint64_t accounted = 0, records = 0;
  bool tail_seen = false;
  for (size_t guard = 0;; ++guard) {
    LAGR_FUZZ_CHECK(guard <= size + 1, "more events than bytes");
    const ReadEvent e = reader.next(&r, &d);
    if (e == ReadEvent::kEnd) break;
    LAGR_FUZZ_CHECK(!tail_seen, "an event after the torn tail");
    if (e == ReadEvent::kDamage) {
      LAGR_FUZZ_CHECK(d.offset == accounted, "damage at %llu, expected %llu", static_cast<unsigned long long>(d.offset),
                      static_cast<unsigned long long>(accounted));
      LAGR_FUZZ_CHECK(d.bytes > 0 && d.offset + d.bytes <= size);
      accounted += d.bytes;
      tail_seen = d.tail;
      continue;
    }
    ++records;
    LAGR_FUZZ_CHECK(r.offset == accounted, "record at %llu, expected %llu", static_cast<unsigned long long>(r.offset),
                    static_cast<unsigned long long>(accounted));
    LAGR_FUZZ_CHECK(r.offset + r.record_bytes() <= size);
    LAGR_FUZZ_CHECK(r.payload == data + r.offset + kHeaderBytes);
    LAGR_FUZZ_CHECK(record_crc32(data + r.offset, r.payload, r.header.payload_bytes) == r.header.crc32);
    accounted += r.record_bytes();

    const uint8_t* p = r.payload;
    const size_t n = r.header.payload_bytes;
    CameraRecord cam;
    if (decode_camera(p, n, &cam) && cam.left_jpeg != nullptr) {
      LAGR_FUZZ_CHECK(cam.left_jpeg >= p && cam.left_jpeg + cam.left_jpeg_bytes <= p + n);
      LAGR_FUZZ_CHECK(cam.right_jpeg >= p && cam.right_jpeg + cam.right_jpeg_bytes <= p + n);
    }
    Status st;
    msg::WheelCommand wc;
    decode_wheel_command(p, n, &st, &wc);
    MapHashRecord mh;
    decode_map_hash(p, n, &mh);
    ScheduleRecord sr;
    if (decode_schedule(p, n, &sr))
      LAGR_FUZZ_CHECK(sr.event == ScheduleEvent::kHanded || sr.event == ScheduleEvent::kAdopted);
    platform::CanFrame cf;
    if (decode_can(p, n, &st, &cf)) LAGR_FUZZ_CHECK(cf.dlc <= 8, "dlc %u", cf.dlc);
    const uint8_t* bytes = nullptr;
    size_t byte_count = 0;
    if (decode_serial(p, n, &st, &bytes, &byte_count)) LAGR_FUZZ_CHECK(bytes >= p && bytes + byte_count <= p + n);
    static control::SensorBatch batch;
    char message[64];
    if (app::decode_vehicle_in(p, n, &st, &batch, message, sizeof message)) {
      LAGR_FUZZ_CHECK(batch.imu_count <= control::SensorBatch::kMaxImu && batch.gps_count <= control::SensorBatch::kMaxGps);
    }
  }
  LAGR_FUZZ_CHECK(accounted == size, "%llu of %zu bytes accounted for", static_cast<unsigned long long>(accounted), size);

  static LogSummary summary;
  summarize_log(data, size, &summary);
  LAGR_FUZZ_CHECK(summary.bytes == size && summary.records == records && summary.torn_tail == tail_seen,
                  "summary: %llu records, tail %d; reader: %llu, %d", static_cast<unsigned long long>(summary.records),
                  summary.torn_tail, static_cast<unsigned long long>(records), tail_seen);
  replay::ReplaySource src;
  Error err;
  const Status s = src.open(data, size, "fuzz", &err);
  if (s != Status::kOk) {
    fuzz::check_error(err, s, "replay source");
    return 0;
  }
  LAGR_FUZZ_CHECK(src.config_text() != nullptr);
  for (uint64_t steps = 0; !src.exhausted(); ++steps) {
    LAGR_FUZZ_CHECK(steps <= records, "the replay walk outlasts the records");
    RecordView next;
    if (src.next(kClock, &next, &err) != Status::kOk) break;
  }
  return 0;
}
