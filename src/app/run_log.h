// `lagr run --log DIR`: the recording side of a run, and what `lagr replay` shares with it.
//
// RunRecorder creates DIR/lagr.log, writes the run's configuration as the config record, and
// wraps the loop's devices (clock, stereo heads, VehicleIo) in recording decorators before the
// loop is initialised, so every input the controller takes and every command it sends is in the
// log, in order. After each cycle it records a hash of the map and of the published
// cost-to-goal when a long-range frame ran: replay compares both. In threaded mode (the robot)
// it also records the loop's long-range schedule, and the map hash per adopted frame instead
// (long_range_schedule_log.h).
//
// The config record is text, "key value" lines (RunConfigText); replay rebuilds the controller
// from it. Numbers are written with %.17g, so doubles come back bit for bit.
#pragma once

#include <cstddef>
#include <cstdint>

#include <memory>

#include "app/logged_vehicle_io.h"
#include "control/driving_loop.h"
#include "control/safety.h"
#include "map/polar_geometry.h"
#include "core/status.h"
#include "log/log_payloads.h"
#include "log/log_writer.h"
#include "platform/linux/log_files.h"
#include "platform/replay/recording_devices.h"

namespace lagr::app {

constexpr char kLogFileName[] = "lagr.log";

// A fixed-size "key value" text.
class RunConfigText {
 public:
  static constexpr size_t kCapacity = 8192;
  void add(const char* key, const char* fmt, ...) __attribute__((format(printf, 3, 4)));
  void add_double(const char* key, double v) { add(key, "%.17g", v); }
  // The calibration of head i as head<i>_<field> keys.
  void add_calib(int head, const StereoCalib& c);
  bool ok() const { return !overflow_; }
  const char* text() const { return buf_; }
  size_t bytes() const { return len_; }

 private:
  char buf_[kCapacity] = {};
  size_t len_ = 0;
  bool overflow_ = false;
};

// Reading the config back. text need not be NUL-terminated.
// @retval false: the key is absent (or its value is longer than cap - 1)
bool config_value(const char* text, size_t bytes, const char* key, char* out, size_t cap);
bool config_double(const char* text, size_t bytes, const char* key, double* out);
bool config_int(const char* text, size_t bytes, const char* key, int* out);
// @retval kOk, kBadFormat (a key missing or malformed: the message names it)
Status config_calib(const char* text, size_t bytes, int head, StereoCalib* out, Error* err);

// The map's cells and the published cost-to-goal, hashed (FNV-1a 64 over every field).
logfmt::MapHashRecord hash_long_range(const control::DrivingLoop& loop);

struct RunLogSettings {
  int jpeg_quality = 90;
  logfmt::SyncPolicy sync = logfmt::SyncPolicy::kPeriodic;
};

// What every run's config holds besides the app's own keys: the loop parameters replay needs
// (long_range, long_range_hz, the origin), the goal, each head's calibration, the kernels.
void add_loop_config(const control::DrivingLoopParams& lp, const control::LoopDevices& dev, double goal_lat_deg,
                     double goal_lon_deg, RunConfigText* out);

// The gate's and the map geometry's parameters (the robot's come from its configuration file).
void add_safety_config(const control::SafetyParams& sp, RunConfigText* out);
void add_geometry_config(const map::PolarGeometryParams& g, RunConfigText* out);
// Replay's side of the above and of add_loop_config's threaded-mode keys: a key that is absent
// keeps *out's value (logs of runs that used the defaults); one that is present must parse.
// @retval kOk, kBadFormat (the message names the key)
Status read_loop_extras(const char* text, size_t bytes, control::DrivingLoopParams* lp, Error* err);
Status read_safety_config(const char* text, size_t bytes, control::SafetyParams* sp, Error* err);
Status read_geometry_config(const char* text, size_t bytes, map::PolarGeometryParams* g, Error* err);

// --log-jpeg-quality and --log-sync (none|periodic|record). @retval false: a bad value (printed)
bool parse_run_log_settings(const char* quality, const char* sync, RunLogSettings* out);


// One log file in a run's log folder, created (never over an old one) with the run's config as
// its first record: what RunRecorder and DeviceRecorder share.
class RunLogFile {
 public:
  RunLogFile() = default;
  RunLogFile(const RunLogFile&) = delete;
  RunLogFile& operator=(const RunLogFile&) = delete;

  // Creates dir (if needed) and dir/name. what names the log in messages.
  // @retval kOk, kInvalidArgument, kIoError, kOutOfMemory
  Status open(const char* dir, const char* name, const RunConfigText& config, const logfmt::LogWriterParams& wp,
              const char* what, Error* err);
  // Syncs and closes. @retval kOk, kIoError
  Status close(Error* err);

  bool is_open() const { return writer_.ready(); }
  logfmt::LogWriter* writer() { return &writer_; }
  const logfmt::LogWriterStats& stats() const { return writer_.stats(); }
  const char* path() const { return path_; }

 private:
  char path_[1100] = {};
  platform::linux_os::PosixAppendFile file_;
  logfmt::LogWriter writer_;
};

class RunRecorder {
 public:
  RunRecorder() = default;
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  // Creates dir (if needed) and dir/lagr.log (never over an old one), writes the config, and
  // replaces dev's clock, heads and io by recording decorators of them. dev->calib gives each
  // head's frame size. Call before DrivingLoop::init.
  // @retval kOk, kInvalidArgument, kIoError, kOutOfMemory
  Status open(const char* dir, const RunConfigText& config, const RunLogSettings& settings,
              control::LoopDevices* dev, Error* err);
  // After every step(): the map hash when a long-range frame ran (lockstep; threaded: nothing).
  void after_step(const control::DrivingLoop& loop, const control::CycleReport& r);
  // Syncs and closes the log. @retval kOk, kIoError
  Status close(Error* err);

  const RunLogFile& file() const { return log_; }  // is it open, its path, its writer's counts

 private:
  RunLogFile log_;
  std::unique_ptr<replay::RecordingClock> clock_;
  std::unique_ptr<replay::RecordingStereoCamera> heads_[control::kMaxLoopHeads];
  std::unique_ptr<RecordingVehicleIo> io_;
  std::unique_ptr<control::LongRangeSchedule> schedule_;
};

constexpr char kDeviceLogFileName[] = "devices.log";

// `lagr run --platform linux --log DIR`: the bytes under the vehicle io, in DIR/devices.log.
// LinuxVehicleIo reads its serial lines and CAN bus on a device thread of its own, so their
// recorders write a log of their own, with its own writer (a writer is single-threaded, and the
// loop's log must not wait on that thread): every GPS and IMU read() and write() with the bytes,
// every CAN receive() and send() with the frame, stamped on the platform clock that lagr.log's
// records use too (streams 7 to 12). Replay does not consume it: the loop's inputs are the
// vehicle_in batches in lagr.log; `lagr log info DIR` summarises both files.
class DeviceRecorder {
 public:
  DeviceRecorder() = default;
  DeviceRecorder(const DeviceRecorder&) = delete;
  DeviceRecorder& operator=(const DeviceRecorder&) = delete;

  // Creates dir (if needed) and dir/devices.log (never over an old one) with `config` as its
  // config record; stamp is the platform clock (thread-safe: it only reads it).
  // @retval kOk, kInvalidArgument, kIoError, kOutOfMemory
  Status open(const char* dir, const RunConfigText& config, const RunLogSettings& settings, platform::Clock* stamp,
              Error* err);
  // Replaces the three devices by recording decorators of them. Call before the device thread
  // starts; from then on only that thread uses them.
  void wrap(platform::SerialPort** gps, platform::SerialPort** imu, platform::CanBus** can);
  // After the device thread stopped: syncs and closes. @retval kOk, kIoError
  Status close(Error* err);

  const RunLogFile& file() const { return log_; }  // is it open, its path, its writer's counts

 private:
  RunLogFile log_;
  platform::Clock* stamp_ = nullptr;
  std::unique_ptr<replay::RecordingSerialPort> gps_, imu_;
  std::unique_ptr<replay::RecordingCanBus> can_;
};

}  // namespace lagr::app
