// The replay home's one cursor over a log: the replay seams (replay_devices.h, the app's
// ReplayVehicleIo) take their records from it in the order the live run made them, and the
// outputs the replayed controller produces are checked here against the recorded ones, payload
// byte for byte.
//
// Order is strict: the next intact record must be of the stream the seam asks for, else the
// replay has diverged (a different build, other kernels, a damaged record) and every later call
// fails with that message. The end of the log (or its torn tail) ends the replay: ended() turns
// true and the seams report kDeviceLost "log ended".
//
// No heap: the log is one span (a mapped file) that must outlive the source.
#pragma once

#include <cstddef>
#include <cstdint>

#include "core/status.h"
#include "log/log_reader.h"
#include "log/log_streams.h"

namespace lagr::replay {

struct OutputCheck {
  uint64_t compared = 0;
  uint64_t mismatched = 0;
  uint64_t unrecorded = 0;  // outputs made after the log ended or the replay diverged (not compared)
  uint64_t compared_by_stream[logfmt::kStreamCount] = {};
  uint64_t mismatched_by_stream[logfmt::kStreamCount] = {};
  char first_mismatch[Error::kMessageBytes] = {};
};

class ReplaySource {
 public:
  // Reads the file header and the config record.
  // @retval kOk, kBadFormat (not a lagr log, no config record; the message names `name` and the
  //         offset)
  Status open(const uint8_t* data, size_t bytes, const char* name, Error* err);
  const char* config_text() const { return config_; }
  size_t config_bytes() const { return config_bytes_; }

  // The next record, which must be of `stream`.
  // @retval kOk, kDeviceLost (the log ended: "log ended at offset N"), kBadFormat (diverged)
  Status next(uint16_t stream, logfmt::RecordView* out, Error* err);
  // Compares an output the replay made with the next record, which must be of `stream`.
  // The payloads are compared byte for byte (t_us only names the output in the message). A
  // mismatch is counted (the first described) and replay goes on.
  // skip: leading payload bytes not compared (the status byte, which the live device chose: the
  // replay seam returns the recorded one, from *recorded). Returns true when a record of the
  // stream was there to compare (*recorded set), false after the end or a divergence.
  bool check_output(uint16_t stream, const uint8_t* payload, size_t bytes, uint64_t t_us, size_t skip,
                    logfmt::RecordView* recorded);

  // The next intact record without consuming it (damage on the way is not counted until it is
  // read). False at the end, after a divergence, or past the end.
  bool peek(logfmt::RecordView* out) const;

  bool ended() const { return ended_; }
  // True when no intact record is left (looks ahead without consuming).
  bool exhausted() const;
  bool diverged() const { return diverged_; }
  const char* stop_reason() const { return stop_reason_; }
  const OutputCheck& outputs() const { return outputs_; }
  // Damaged stretches skipped so far, and the first of them.
  int damaged() const { return damaged_; }
  const logfmt::LogDamage& first_damage() const { return first_damage_; }
  bool torn_tail() const { return torn_tail_; }
  uint64_t tail_offset() const { return tail_offset_; }
  uint64_t records_read() const { return records_; }

 private:
  // The next intact record, noting damage on the way. False at the end.
  bool read(logfmt::RecordView* out);
  const char* name_ = "log";
  logfmt::LogReader reader_{nullptr, 0};
  const char* config_ = "";
  size_t config_bytes_ = 0;
  bool ended_ = false;
  bool diverged_ = false;
  char stop_reason_[Error::kMessageBytes] = {};
  OutputCheck outputs_;
  int damaged_ = 0;
  logfmt::LogDamage first_damage_;
  bool torn_tail_ = false;
  uint64_t tail_offset_ = 0;
  uint64_t records_ = 0;
};

}  // namespace lagr::replay
