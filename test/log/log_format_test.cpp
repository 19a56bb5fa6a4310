// The record format: a seeded round trip of random records through the writer and reader; a
// flipped bit anywhere in a middle record is reported at that record (offset, stream) and
// skipped with every other record intact; a log cut at any byte of its last record reads every
// record before it and reports the torn tail where it starts; garbage between records is
// resynchronised past; the payload codecs round trip and refuse short or long payloads; the
// writer allocates nothing per record and syncs by its policy.
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "log/log_payloads.h"
#include "log/log_reader.h"
#include "log/log_streams.h"
#include "log/log_writer.h"
#include "test/log/memory_file.h"
#include "test/support/alloc_counter.h"
#include "test/support/test_util.h"

namespace lagr::logfmt {
namespace {

struct Expected {
  uint16_t stream;
  uint64_t t_us;
  std::string payload;
  uint64_t offset;
};

// A log of n random records (after the file header) with payloads up to max_bytes.
std::vector<Expected> write_random(uint64_t seed, int n, size_t max_bytes, testing::MemoryAppendFile* file) {
  std::mt19937_64 rng(seed);
  LogWriterParams p;
  p.sync = SyncPolicy::kNone;
  p.max_payload_bytes = max_bytes;
  static LogWriter* w = nullptr;
  delete w;
  w = new LogWriter;
  Error err;
  EXPECT_EQ(w->init(file, p, &err), Status::kOk) << err.message;
  std::vector<Expected> out;
  for (int i = 0; i < n; ++i) {
    Expected e;
    e.stream = static_cast<uint16_t>(rng() % kStreamCount);
    e.t_us = rng() % 1000000000ULL;
    // Some payloads are empty, some full of sync words, to make resynchronisation work for it.
    const size_t len = rng() % 4 == 0 ? 0 : rng() % (max_bytes + 1);
    e.payload.resize(len);
    const bool syncs = rng() % 5 == 0;
    for (size_t k = 0; k < len; ++k) e.payload[k] = syncs ? static_cast<char>(kSync[k % 4]) : static_cast<char>(rng());
    e.offset = file->bytes_.size();
    EXPECT_EQ(w->append(e.stream, e.t_us, e.payload.data(), len, &err), Status::kOk) << err.message;
    out.push_back(e);
  }
  return out;
}

struct ReadBack {
  std::vector<RecordView> records;
  std::vector<LogDamage> damage;
};

ReadBack read_all(const std::string& bytes) {
  ReadBack rb;
  LogReader reader(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  RecordView r;
  LogDamage d;
  for (int guard = 0; guard < 1000000; ++guard) {
    const ReadEvent e = reader.next(&r, &d);
    if (e == ReadEvent::kEnd) break;
    if (e == ReadEvent::kRecord) rb.records.push_back(r);
    else rb.damage.push_back(d);
  }
  return rb;
}

void expect_record(const RecordView& r, const Expected& e, const std::string& where) {
  SCOPED_TRACE(where);
  EXPECT_EQ(r.header.stream, e.stream);
  EXPECT_EQ(r.header.t_us, e.t_us);
  EXPECT_EQ(r.offset, e.offset);
  ASSERT_EQ(r.header.payload_bytes, e.payload.size());
  EXPECT_EQ(std::memcmp(r.payload, e.payload.data(), e.payload.size()), 0);
}

TEST(LogFormat, RandomRecordsRoundTrip) {
  const uint64_t seed = testing::test_seed(11);
  SCOPED_TRACE(testing::seed_trace(seed));
  testing::MemoryAppendFile f;
  const std::vector<Expected> exp = write_random(seed, 300, 3000, &f);
  const ReadBack rb = read_all(f.bytes_);
  EXPECT_TRUE(rb.damage.empty());
  ASSERT_EQ(rb.records.size(), exp.size() + 1);
  EXPECT_EQ(rb.records[0].header.stream, kFileHeader);
  EXPECT_EQ(std::memcmp(rb.records[0].payload, kFormatMagic, sizeof kFormatMagic - 1), 0);
  for (size_t i = 0; i < exp.size(); ++i) expect_record(rb.records[i + 1], exp[i], "record " + std::to_string(i));
}

TEST(LogFormat, AFlippedBitInAMiddleRecordIsReportedAndSkipped) {
  const uint64_t seed = testing::test_seed(12);
  SCOPED_TRACE(testing::seed_trace(seed));
  testing::MemoryAppendFile f;
  const std::vector<Expected> exp = write_random(seed, 40, 400, &f);
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 200; ++trial) {
    const size_t victim = 5 + rng() % 30;
    const size_t size = kHeaderBytes + exp[victim].payload.size();
    const size_t byte = exp[victim].offset + rng() % size;
    const int bit = static_cast<int>(rng() % 8);
    SCOPED_TRACE("record " + std::to_string(victim) + " byte " + std::to_string(byte) + " bit " + std::to_string(bit));
    std::string bad = f.bytes_;
    bad[byte] = static_cast<char>(bad[byte] ^ (1 << bit));
    const ReadBack rb = read_all(bad);
    ASSERT_EQ(rb.damage.size(), 1u);
    const LogDamage& d = rb.damage[0];
    EXPECT_EQ(d.offset, exp[victim].offset);
    EXPECT_EQ(d.bytes, size);
    EXPECT_FALSE(d.tail);
    // Unless the flip hit the sync word or the stream field, the damaged record's stream is named.
    const size_t in_record = byte - exp[victim].offset;
    if (in_record >= 8) {
      EXPECT_TRUE(d.stream_known);
      EXPECT_EQ(d.stream, exp[victim].stream);
    }
    ASSERT_EQ(rb.records.size(), exp.size());  // every record but the damaged one (and the header)
    for (size_t i = 0, k = 1; i < exp.size(); ++i) {
      if (i == victim) continue;
      expect_record(rb.records[k++], exp[i], "record " + std::to_string(i));
    }
  }
}

TEST(LogFormat, ATornTailKeepsEverythingBeforeIt) {
  const uint64_t seed = testing::test_seed(13);
  SCOPED_TRACE(testing::seed_trace(seed));
  testing::MemoryAppendFile f;
  const std::vector<Expected> exp = write_random(seed, 20, 200, &f);
  const Expected& last = exp.back();
  for (size_t cut = last.offset + 1; cut < f.bytes_.size(); ++cut) {
    SCOPED_TRACE("cut at " + std::to_string(cut));
    const std::string torn = f.bytes_.substr(0, cut);  // the views point into it
    const ReadBack rb = read_all(torn);
    ASSERT_EQ(rb.records.size(), exp.size());  // the header and all but the last
    for (size_t i = 0; i + 1 < exp.size(); ++i) expect_record(rb.records[i + 1], exp[i], "record " + std::to_string(i));
    ASSERT_EQ(rb.damage.size(), 1u);
    EXPECT_TRUE(rb.damage[0].tail);
    EXPECT_EQ(rb.damage[0].offset, last.offset);
    EXPECT_EQ(rb.damage[0].bytes, cut - last.offset);
  }
  // Cut exactly at a record boundary: no tail at all.
  const std::string cut_clean = f.bytes_.substr(0, last.offset);
  const ReadBack whole = read_all(cut_clean);
  EXPECT_TRUE(whole.damage.empty());
  EXPECT_EQ(whole.records.size(), exp.size());
}

TEST(LogFormat, GarbageBetweenRecordsIsSkipped) {
  const uint64_t seed = testing::test_seed(14);
  SCOPED_TRACE(testing::seed_trace(seed));
  testing::MemoryAppendFile f;
  const std::vector<Expected> exp = write_random(seed, 10, 100, &f);
  std::string bad = f.bytes_.substr(0, exp[5].offset);
  // Garbage with a false sync word and a plausible header in it.
  std::string junk = "noise";
  junk.append(reinterpret_cast<const char*>(kSync), 4);
  junk.append(30, '\x01');
  bad += junk + f.bytes_.substr(exp[5].offset);
  const ReadBack rb = read_all(bad);
  ASSERT_EQ(rb.damage.size(), 1u);
  EXPECT_EQ(rb.damage[0].offset, exp[5].offset);
  EXPECT_EQ(rb.damage[0].bytes, junk.size());
  EXPECT_FALSE(rb.damage[0].stream_known);
  EXPECT_EQ(rb.records.size(), exp.size() + 1);
}

TEST(LogFormat, ALengthBeyondTheMaximumIsDamageNotAnAllocation) {
  testing::MemoryAppendFile f;
  const std::vector<Expected> exp = write_random(15, 6, 50, &f);
  std::string bad = f.bytes_;
  put_u32(reinterpret_cast<uint8_t*>(&bad[exp[2].offset + 8]), 0xFFFFFFF0u);
  const ReadBack rb = read_all(bad);
  ASSERT_EQ(rb.damage.size(), 1u);
  EXPECT_EQ(rb.damage[0].why, ParseResult::kBadLength);
  EXPECT_EQ(rb.damage[0].stream, exp[2].stream);
  EXPECT_EQ(rb.records.size(), exp.size());
}

TEST(LogWriter, AllocatesNothingPerRecordAndSyncsByPolicy) {
  testing::MemoryAppendFile f;
  f.bytes_.reserve(1 << 20);
  LogWriter w;
  LogWriterParams p;
  p.sync = SyncPolicy::kPeriodic;
  p.sync_period_us = 1000000;
  p.max_payload_bytes = 1000;
  Error err;
  ASSERT_EQ(w.init(&f, p, &err), Status::kOk) << err.message;
  const int syncs0 = f.syncs_;
  uint8_t payload[600] = {};
  {
    testing::AllocCounter count;
    for (int i = 0; i < 100; ++i) {
      ByteSink& s = w.begin(kClock, static_cast<uint64_t>(i) * 100000);  // 10 s at 10 Hz
      s.bytes(payload, sizeof payload);
      ASSERT_EQ(w.commit(&err), Status::kOk) << err.message;
    }
    EXPECT_EQ(count.allocations(), 0u);
  }
  EXPECT_EQ(f.syncs_ - syncs0, 9);  // at 1, 2, ... 9 s of log time (the header synced at 0)
  // A payload over the maximum is refused whole, and the log stays readable.
  ByteSink& s = w.begin(kCamera, 1);
  s.bytes(payload, sizeof payload);
  s.bytes(payload, sizeof payload);
  EXPECT_EQ(w.commit(&err), Status::kTooLarge);
  EXPECT_NE(strstr(err.message, "camera"), nullptr) << err.message;
  const ReadBack rb = read_all(f.bytes_);
  EXPECT_EQ(rb.records.size(), 101u);
  EXPECT_TRUE(rb.damage.empty());
  // Every record: each reaches the file in one append.
  EXPECT_EQ(f.appends_, 101);
}

TEST(LogWriter, EveryRecordPolicySyncsEachAndAFailingFileIsAnError) {
  testing::MemoryAppendFile f;
  LogWriter w;
  LogWriterParams p;
  p.sync = SyncPolicy::kEveryRecord;
  Error err;
  ASSERT_EQ(w.init(&f, p, &err), Status::kOk);
  for (int i = 0; i < 5; ++i) ASSERT_EQ(w.append(kClock, i, nullptr, 0, &err), Status::kOk);
  EXPECT_EQ(f.syncs_, 6);
  f.fail_after_ = f.appends_;
  EXPECT_EQ(w.append(kClock, 9, nullptr, 0, &err), Status::kIoError);
  EXPECT_NE(strstr(err.message, "memory"), nullptr);
  EXPECT_EQ(w.stats().failures, 1u);
}

TEST(LogPayloads, RoundTripAndRefuseWrongLengths) {
  uint8_t buf[4096];
  // Camera.
  const uint8_t left[5] = {1, 2, 3, 4, 5}, right[3] = {9, 8, 7};
  CameraRecord c;
  c.head = 1;
  c.sequence = 77;
  c.frame_t_us = 123456789;
  c.width = 512;
  c.height = 384;
  c.left_jpeg = left;
  c.left_jpeg_bytes = 5;
  c.right_jpeg = right;
  c.right_jpeg_bytes = 3;
  ByteSink s(buf, sizeof buf);
  encode_camera(c, &s);
  ASSERT_TRUE(s.ok());
  CameraRecord d;
  ASSERT_TRUE(decode_camera(buf, s.size(), &d));
  EXPECT_EQ(d.head, 1);
  EXPECT_EQ(d.sequence, 77u);
  EXPECT_EQ(d.frame_t_us, 123456789u);
  EXPECT_EQ(d.left_jpeg_bytes, 5u);
  EXPECT_EQ(std::memcmp(d.right_jpeg, right, 3), 0);
  EXPECT_FALSE(decode_camera(buf, s.size() - 1, &d));
  EXPECT_FALSE(decode_camera(buf, s.size() + 1, &d));
  // A failed grab keeps its message.
  CameraRecord lost;
  lost.status = Status::kDeviceLost;
  snprintf(lost.message, sizeof lost.message, "head 0: ENODEV");
  ByteSink s2(buf, sizeof buf);
  encode_camera(lost, &s2);
  ASSERT_TRUE(decode_camera(buf, s2.size(), &d));
  EXPECT_EQ(d.status, Status::kDeviceLost);
  EXPECT_STREQ(d.message, "head 0: ENODEV");
  buf[1] = 200;  // not a Status
  EXPECT_FALSE(decode_camera(buf, s2.size(), &d));
  // Wheel command: floats bit for bit.
  msg::WheelCommand w;
  w.t_us = 5;
  w.left_mps = 0.1f;
  w.right_mps = -1.0e-38f;
  ByteSink s3(buf, sizeof buf);
  encode_wheel_command(Status::kTimeout, w, &s3);
  Status st;
  msg::WheelCommand w2;
  ASSERT_TRUE(decode_wheel_command(buf, s3.size(), &st, &w2));
  EXPECT_EQ(st, Status::kTimeout);
  EXPECT_EQ(std::memcmp(&w2.right_mps, &w.right_mps, 4), 0);
  EXPECT_EQ(w2.left_mps, w.left_mps);
  EXPECT_FALSE(decode_wheel_command(buf, s3.size() - 1, &st, &w2));
  // CAN.
  platform::CanFrame cf;
  cf.id = 0x1ABCDEF;
  cf.extended = true;
  cf.dlc = 8;
  for (int i = 0; i < 8; ++i) cf.data[i] = static_cast<uint8_t>(i * 17);
  cf.t_us = 42;
  ByteSink s4(buf, sizeof buf);
  encode_can(Status::kOk, cf, &s4);
  platform::CanFrame cf2;
  ASSERT_TRUE(decode_can(buf, s4.size(), &st, &cf2));
  EXPECT_EQ(cf2.id, cf.id);
  EXPECT_TRUE(cf2.extended);
  EXPECT_FALSE(cf2.rtr);
  EXPECT_EQ(std::memcmp(cf2.data, cf.data, 8), 0);
  buf[6] = 9;  // dlc 9
  EXPECT_FALSE(decode_can(buf, s4.size(), &st, &cf2));
  // The threaded loop's schedule: round trip; short, long and unknown events refused.
  ScheduleRecord sr;
  sr.event = ScheduleEvent::kAdopted;
  sr.frame = 0x0102030405060708ULL;
  sr.field_frame = 7;
  ByteSink s5(buf, sizeof buf);
  encode_schedule(sr, &s5);
  ASSERT_EQ(s5.size(), 17u);
  ScheduleRecord sr2;
  ASSERT_TRUE(decode_schedule(buf, s5.size(), &sr2));
  EXPECT_EQ(sr2.event, ScheduleEvent::kAdopted);
  EXPECT_EQ(sr2.frame, sr.frame);
  EXPECT_EQ(sr2.field_frame, 7u);
  EXPECT_FALSE(decode_schedule(buf, s5.size() - 1, &sr2));
  EXPECT_FALSE(decode_schedule(buf, s5.size() + 1, &sr2));
  buf[0] = 3;
  EXPECT_FALSE(decode_schedule(buf, s5.size(), &sr2));
  // A sink that overflows says so and keeps nothing past its capacity.
  ByteSink tiny(buf, 3);
  tiny.u32(1);
  EXPECT_FALSE(tiny.ok());
}

}  // namespace
}  // namespace lagr::logfmt
