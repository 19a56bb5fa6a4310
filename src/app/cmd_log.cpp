// `lagr log info DIR|FILE`: what a log holds (src/log/README.md): its size and duration, each
// stream's records, bytes, rate and gaps, damaged stretches (offset, stream, bytes skipped) and
// where a torn tail stopped the reader. Exit status 0 for an intact log, 1 for a damaged one or
// an unreadable file. For a folder with a devices.log beside lagr.log (a robot run: the serial
// bytes and CAN frames, app/run_log.h) the same summary follows for that file.
#include <sys/stat.h>

#include <cstdio>
#include <cstring>

#include "app/command.h"
#include "app/run_log.h"
#include "log/log_summary.h"
#include "platform/linux/log_files.h"

namespace lagr::app {
namespace {

// DIR/lagr.log for a folder, the path itself for a file.
bool log_path(const char* arg, char* out, size_t cap) {
  struct stat st;
  const bool dir = stat(arg, &st) == 0 && S_ISDIR(st.st_mode);
  if (dir) snprintf(out, cap, "%s/%s", arg, kLogFileName);
  else snprintf(out, cap, "%s", arg);
  return dir;
}

void print_damage(const char* what, const logfmt::LogDamage& d) {
  printf("%s: offset=%llu bytes=%llu stream=%s why=\"%s\"\n", what, static_cast<unsigned long long>(d.offset),
         static_cast<unsigned long long>(d.bytes), d.stream_known ? logfmt::stream_name(d.stream) : "unknown",
         logfmt::parse_result_name(d.why));
}

// One file's summary. @return 0 intact, 1 damaged or unreadable
int summarize_file(const char* path) {
  platform::linux_os::MappedFile file;
  Error err;
  if (file.open(path, &err) != Status::kOk) {
    fprintf(stderr, "log: %s\n", err.message);
    return 1;
  }
  static logfmt::LogSummary s;
  logfmt::summarize_log(file.data(), file.bytes(), &s);
  printf("log: %s bytes=%llu records=%llu format=%s\n", path, static_cast<unsigned long long>(s.bytes),
         static_cast<unsigned long long>(s.records), s.header_ok ? "lagr-log-1" : "unknown");
  const double dur = s.duration_s();
  printf("duration_s=%.3f first_t_s=%.3f last_t_s=%.3f size_mb_per_min=%.1f\n", dur, s.first_t_us * 1e-6,
         s.last_t_us * 1e-6, dur > 0 ? s.bytes * 1e-6 * 60.0 / dur : 0.0);
  for (int k = 0; k < logfmt::kStreamCount; ++k) {
    const logfmt::StreamSummary& st = s.streams[k];
    if (st.records == 0) continue;
    printf("stream %-13s records=%-7llu bytes=%-10llu rate_hz=%-8.2f max_interval_ms=%-8.1f gaps=%llu%s\n",
           logfmt::stream_name(static_cast<uint16_t>(k)), static_cast<unsigned long long>(st.records),
           static_cast<unsigned long long>(st.bytes), st.rate_hz(), st.max_interval_us * 1e-3,
           static_cast<unsigned long long>(st.gaps), logfmt::stream_is_output(static_cast<uint16_t>(k)) ? " (output)" : "");
  }
  if (s.unknown_stream_records) printf("unknown-stream records=%llu\n", static_cast<unsigned long long>(s.unknown_stream_records));
  printf("damaged=%d damaged_bytes=%llu\n", s.damaged, static_cast<unsigned long long>(s.damaged_bytes));
  for (int i = 0; i < s.damaged && i < logfmt::LogSummary::kMaxDamageReports; ++i) print_damage("damaged", s.damage[i]);
  if (s.torn_tail) print_damage("torn_tail", s.tail);
  else printf("torn_tail: none\n");
  return s.header_ok && s.damaged == 0 && !s.torn_tail ? 0 : 1;
}

int run_log(int argc, char** argv) {
  if (argc != 3 || strcmp(argv[1], "info") != 0) {
    fprintf(stderr, "usage: lagr log info DIR|FILE\n");
    return 2;
  }
  char path[1200];
  const bool dir = log_path(argv[2], path, sizeof path);
  int rc = summarize_file(path);
  // A robot run's folder also holds the device thread's log (serial bytes, CAN frames).
  char devices[1200];
  snprintf(devices, sizeof devices, "%s/%s", argv[2], kDeviceLogFileName);
  struct stat st;
  if (dir && stat(devices, &st) == 0) rc |= summarize_file(devices);
  return rc;
}

}  // namespace

LAGR_COMMAND("log", "info DIR|FILE", "summarise a recorded log: duration, streams, rates, gaps, damaged records",
             run_log);

}  // namespace lagr::app
