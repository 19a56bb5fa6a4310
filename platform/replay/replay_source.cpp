#include "platform/replay/replay_source.h"

#include <cstdio>
#include <cstring>

#include "log/log_streams.h"

namespace lagr::replay {

bool ReplaySource::read(logfmt::RecordView* out) {
  for (;;) {
    logfmt::LogDamage d;
    const logfmt::ReadEvent e = reader_.next(out, &d);
    if (e == logfmt::ReadEvent::kRecord) {
      ++records_;
      return true;
    }
    if (e == logfmt::ReadEvent::kEnd) return false;
    if (d.tail) {
      torn_tail_ = true;
      tail_offset_ = d.offset;
      return false;
    }
    if (damaged_++ == 0) first_damage_ = d;
  }
}

bool ReplaySource::exhausted() const {
  if (ended_ || diverged_) return true;
  logfmt::LogReader ahead = reader_;
  logfmt::RecordView r;
  logfmt::LogDamage d;
  for (;;) {
    const logfmt::ReadEvent e = ahead.next(&r, &d);
    if (e == logfmt::ReadEvent::kRecord) return false;
    if (e == logfmt::ReadEvent::kEnd || d.tail) return true;
  }
}

bool ReplaySource::peek(logfmt::RecordView* out) const {
  if (ended_ || diverged_) return false;
  logfmt::LogReader ahead = reader_;
  logfmt::LogDamage d;
  for (;;) {
    const logfmt::ReadEvent e = ahead.next(out, &d);
    if (e == logfmt::ReadEvent::kRecord) return true;
    if (e == logfmt::ReadEvent::kEnd || d.tail) return false;
  }
}

Status ReplaySource::open(const uint8_t* data, size_t bytes, const char* name, Error* err) {
  name_ = name;
  reader_ = logfmt::LogReader(data, bytes);
  logfmt::RecordView r;
  const size_t magic = sizeof logfmt::kFormatMagic - 1;
  if (!read(&r) || r.offset != 0 || r.header.stream != logfmt::kFileHeader || r.header.payload_bytes < magic ||
      std::memcmp(r.payload, logfmt::kFormatMagic, magic) != 0)
    return fail(err, Status::kBadFormat, "%s: not a lagr log (no intact file header at offset 0)", name);
  if (!read(&r) || r.header.stream != logfmt::kConfig)
    return fail(err, Status::kBadFormat, "%s: no config record after the file header", name);
  config_ = reinterpret_cast<const char*>(r.payload);
  config_bytes_ = r.header.payload_bytes;
  return Status::kOk;
}

Status ReplaySource::next(uint16_t stream, logfmt::RecordView* out, Error* err) {
  if (diverged_ || ended_) {
    return fail(err, diverged_ ? Status::kBadFormat : Status::kDeviceLost, "%s", stop_reason_);
  }
  if (!read(out)) {
    ended_ = true;
    snprintf(stop_reason_, sizeof stop_reason_, "%s: log ended at offset %llu%s", name_,
             static_cast<unsigned long long>(torn_tail_ ? tail_offset_ : reader_.intact_end()),
             torn_tail_ ? " (torn tail)" : "");
    return fail(err, Status::kDeviceLost, "%s", stop_reason_);
  }
  if (out->header.stream != stream) {
    diverged_ = true;
    snprintf(stop_reason_, sizeof stop_reason_, "%s: replay diverged at offset %llu: the controller asked for %s, the log has %s",
             name_, static_cast<unsigned long long>(out->offset), logfmt::stream_name(stream),
             logfmt::stream_name(out->header.stream));
    return fail(err, Status::kBadFormat, "%s", stop_reason_);
  }
  return Status::kOk;
}

bool ReplaySource::check_output(uint16_t stream, const uint8_t* payload, size_t bytes, uint64_t t_us, size_t skip,
                                logfmt::RecordView* recorded) {
  logfmt::RecordView& r = *recorded;
  // After the end or a divergence (already reported) nothing more is compared.
  if (ended_ || diverged_) {
    ++outputs_.unrecorded;
    return false;
  }
  Error err;
  const Status s = next(stream, &r, &err);
  if (s == Status::kDeviceLost) {
    ++outputs_.unrecorded;
    return false;
  }
  ++outputs_.compared;
  if (stream < logfmt::kStreamCount) ++outputs_.compared_by_stream[stream];
  const bool same = s == Status::kOk && r.header.payload_bytes == bytes && bytes >= skip &&
                    std::memcmp(r.payload + skip, payload + skip, bytes - skip) == 0;
  if (!same && stream < logfmt::kStreamCount) ++outputs_.mismatched_by_stream[stream];
  if (!same && outputs_.mismatched++ == 0) {
    if (s != Status::kOk) snprintf(outputs_.first_mismatch, sizeof outputs_.first_mismatch, "%s", err.message);
    else
      snprintf(outputs_.first_mismatch, sizeof outputs_.first_mismatch,
               "%s at offset %llu (t=%.3f s) differs from the replay's", logfmt::stream_name(stream),
               static_cast<unsigned long long>(r.offset), t_us * 1e-6);
  }
  return s == Status::kOk;
}

}  // namespace lagr::replay
