#include "app/run_log.h"

#include <cstdarg>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <new>

#include "app/long_range_schedule_log.h"
#include "kernels/registry.h"
#include "log/log_streams.h"
#include "platform/sim/frame_files.h"

namespace lagr::app {
namespace {

// The calibration's fields with their config keys, in one table for writing and reading.
struct CalibField {
  const char* key;
  double StereoCalib::*field;
};
constexpr CalibField kCalibFields[] = {
    {"fx_px", &StereoCalib::fx_px},          {"fy_px", &StereoCalib::fy_px},     {"cx_px", &StereoCalib::cx_px},
    {"cy_px", &StereoCalib::cy_px},          {"baseline_m", &StereoCalib::baseline_m}, {"x_m", &StereoCalib::x_m},
    {"y_m", &StereoCalib::y_m},              {"height_m", &StereoCalib::height_m}, {"yaw_rad", &StereoCalib::yaw_rad},
    {"pitch_down_rad", &StereoCalib::pitch_down_rad}, {"roll_rad", &StereoCalib::roll_rad},
};

// The pose filter's tuning (the origin has its own keys), the gate's watchdogs, the map's geometry.
struct EkfField {
  const char* key;
  double pose::PoseEkfParams::*field;
};
constexpr EkfField kEkfFields[] = {
    {"ekf_gyro_noise_radps", &pose::PoseEkfParams::gyro_noise_radps},
    {"ekf_gyro_bias_walk_radps2", &pose::PoseEkfParams::gyro_bias_walk_radps2},
    {"ekf_accel_noise_mps2", &pose::PoseEkfParams::accel_noise_mps2},
    {"ekf_odo_speed_sigma_mps", &pose::PoseEkfParams::odo_speed_sigma_mps},
    {"ekf_odo_yaw_rate_sigma_radps", &pose::PoseEkfParams::odo_yaw_rate_sigma_radps},
    {"ekf_track_width_m", &pose::PoseEkfParams::track_width_m},
    {"ekf_gps_sigma_m", &pose::PoseEkfParams::gps_sigma_m},
    {"ekf_gps_speed_sigma_mps", &pose::PoseEkfParams::gps_speed_sigma_mps},
    {"ekf_gps_track_sigma_deg", &pose::PoseEkfParams::gps_track_sigma_deg},
    {"ekf_gps_track_min_speed_mps", &pose::PoseEkfParams::gps_track_min_speed_mps},
    {"ekf_gate_chi2_1dof", &pose::PoseEkfParams::gate_chi2_1dof},
    {"ekf_gate_chi2_2dof", &pose::PoseEkfParams::gate_chi2_2dof},
    {"ekf_reject_timeout_s", &pose::PoseEkfParams::reject_timeout_s},
    {"ekf_gps_jump_m", &pose::PoseEkfParams::gps_jump_m},
    {"ekf_gps_jump_window_s", &pose::PoseEkfParams::gps_jump_window_s},
    {"ekf_initial_yaw_rad", &pose::PoseEkfParams::initial_yaw_rad},
    {"ekf_initial_yaw_sigma_rad", &pose::PoseEkfParams::initial_yaw_sigma_rad},
};
struct SafetyU64Field {
  const char* key;
  uint64_t control::SafetyParams::*field;
};
constexpr SafetyU64Field kSafetyU64Fields[] = {
    {"safety_drive_heartbeat_timeout_us", &control::SafetyParams::drive_heartbeat_timeout_us},
    {"safety_io_node_timeout_us", &control::SafetyParams::io_node_timeout_us},
    {"safety_camera_timeout_us", &control::SafetyParams::camera_timeout_us},
    {"safety_resume_hold_us", &control::SafetyParams::resume_hold_us},
};
struct GeometryField {
  const char* key;
  double map::PolarGeometryParams::*field;
};
constexpr GeometryField kGeometryFields[] = {
    {"map_cell_res_m", &map::PolarGeometryParams::cell_res_m},
    {"map_disc_radius_m", &map::PolarGeometryParams::disc_radius_m},
    {"map_camera_height_m", &map::PolarGeometryParams::camera_height_m},
    {"map_ray_height_at_rmin_m", &map::PolarGeometryParams::ray_height_at_rmin_m},
};

bool config_u64(const char* text, size_t bytes, const char* key, uint64_t* out) {
  char v[32];
  if (!config_value(text, bytes, key, v, sizeof v)) return false;
  char* end = nullptr;
  const unsigned long long n = strtoull(v, &end, 10);
  if (end == v || *end != '\0') return false;
  *out = n;
  return true;
}

}  // namespace

void RunConfigText::add(const char* key, const char* fmt, ...) {
  if (overflow_) return;
  const int k = snprintf(buf_ + len_, kCapacity - len_, "%s ", key);
  if (k < 0 || static_cast<size_t>(k) >= kCapacity - len_) {
    overflow_ = true;
    return;
  }
  len_ += static_cast<size_t>(k);
  va_list ap;
  va_start(ap, fmt);
  const int v = vsnprintf(buf_ + len_, kCapacity - len_, fmt, ap);
  va_end(ap);
  if (v < 0 || static_cast<size_t>(v) + 1 >= kCapacity - len_) {
    overflow_ = true;
    return;
  }
  len_ += static_cast<size_t>(v);
  buf_[len_++] = '\n';
  buf_[len_] = '\0';
}

void RunConfigText::add_calib(int head, const StereoCalib& c) {
  char key[64];
  snprintf(key, sizeof key, "head%d_width_px", head);
  add(key, "%d", c.width_px);
  snprintf(key, sizeof key, "head%d_height_px", head);
  add(key, "%d", c.height_px);
  for (const CalibField& f : kCalibFields) {
    snprintf(key, sizeof key, "head%d_%s", head, f.key);
    add_double(key, c.*f.field);
  }
}

bool config_value(const char* text, size_t bytes, const char* key, char* out, size_t cap) {
  const size_t klen = strlen(key);
  size_t i = 0;
  while (i < bytes) {
    size_t e = i;
    while (e < bytes && text[e] != '\n') ++e;
    if (e - i > klen && memcmp(text + i, key, klen) == 0 && text[i + klen] == ' ') {
      const size_t vlen = e - (i + klen + 1);
      if (vlen + 1 > cap) return false;
      memcpy(out, text + i + klen + 1, vlen);
      out[vlen] = '\0';
      return true;
    }
    i = e + 1;
  }
  return false;
}

bool config_double(const char* text, size_t bytes, const char* key, double* out) {
  char v[64];
  if (!config_value(text, bytes, key, v, sizeof v)) return false;
  char* end = nullptr;
  const double d = strtod(v, &end);
  if (end == v || *end != '\0') return false;
  *out = d;
  return true;
}

bool config_int(const char* text, size_t bytes, const char* key, int* out) {
  char v[32];
  if (!config_value(text, bytes, key, v, sizeof v)) return false;
  char* end = nullptr;
  const long n = strtol(v, &end, 10);
  if (end == v || *end != '\0' || n < -1000000000L || n > 1000000000L) return false;
  *out = static_cast<int>(n);
  return true;
}

Status config_calib(const char* text, size_t bytes, int head, StereoCalib* out, Error* err) {
  char key[64];
  StereoCalib c;
  snprintf(key, sizeof key, "head%d_width_px", head);
  bool ok = config_int(text, bytes, key, &c.width_px);
  if (ok) {
    snprintf(key, sizeof key, "head%d_height_px", head);
    ok = config_int(text, bytes, key, &c.height_px);
  }
  for (const CalibField& f : kCalibFields) {
    if (!ok) break;
    snprintf(key, sizeof key, "head%d_%s", head, f.key);
    ok = config_double(text, bytes, key, &(c.*f.field));
  }
  if (!ok) return fail(err, Status::kBadFormat, "log config: %s is missing or malformed", key);
  *out = c;
  return Status::kOk;
}

logfmt::MapHashRecord hash_long_range(const control::DrivingLoop& loop) {
  logfmt::MapHashRecord r;
  r.long_range_frames = loop.long_range_frames();
  r.map_hash = hash_map_cells(loop.long_range().map());
  r.cost_to_goal_hash = hash_cost_to_goal(loop.goal_field());
  return r;
}

void add_loop_config(const control::DrivingLoopParams& lp, const control::LoopDevices& dev, double goal_lat_deg,
                     double goal_lon_deg, RunConfigText* out) {
  out->add("long_range", "%s", lp.long_range ? "on" : "off");
  out->add_double("long_range_hz", lp.long_range_hz);
  out->add_double("origin_lat_deg", lp.ekf.origin_lat_deg);
  out->add_double("origin_lon_deg", lp.ekf.origin_lon_deg);
  out->add_double("origin_alt_m", lp.ekf.origin_alt_m);
  out->add_double("goal_lat_deg", goal_lat_deg);
  out->add_double("goal_lon_deg", goal_lon_deg);
  out->add("threaded_long_range", "%s", lp.threaded_long_range ? "on" : "off");
  out->add("alternate_heads", "%s", lp.alternate_heads ? "on" : "off");
  out->add("grab_timeout_us", "%llu", static_cast<unsigned long long>(lp.grab_timeout_us));
  out->add("camera_timeouts_for_fault", "%d", lp.camera_timeouts_for_fault);
  out->add("carry_keeps_map", "%s", lp.carry_keeps_map ? "on" : "off");
  for (const EkfField& f : kEkfFields) out->add_double(f.key, lp.ekf.*f.field);
  out->add("head_count", "%d", dev.head_count);
  for (int i = 0; i < dev.head_count; ++i) out->add_calib(i, dev.calib[i]);
  char kernels[2048];
  kernels::describe_kernels(kernels, sizeof kernels);
  for (char* p = kernels; *p; ++p)
    if (*p == '\n') *p = ';';
  out->add("kernels", "%s", kernels);
}

void add_safety_config(const control::SafetyParams& sp, RunConfigText* out) {
  for (const SafetyU64Field& f : kSafetyU64Fields)
    out->add(f.key, "%llu", static_cast<unsigned long long>(sp.*f.field));
  out->add_double("safety_resume_max_command_mps", sp.resume_max_command_mps);
  out->add("safety_camera_heads", "%d", sp.camera_heads);
}

void add_geometry_config(const map::PolarGeometryParams& g, RunConfigText* out) {
  for (const GeometryField& f : kGeometryFields) out->add_double(f.key, g.*f.field);
  out->add("map_hyperbolic_rings", "%d", g.hyperbolic_rings);
  out->add("map_bearing_bins", "%d", g.bearing_bins);
}

Status read_loop_extras(const char* t, size_t n, control::DrivingLoopParams* lp, Error* err) {
  char v[16];
  if (config_value(t, n, "threaded_long_range", v, sizeof v)) lp->threaded_long_range = strcmp(v, "on") == 0;
  if (config_value(t, n, "alternate_heads", v, sizeof v)) lp->alternate_heads = strcmp(v, "on") == 0;
  if (config_value(t, n, "grab_timeout_us", v, sizeof v) && !config_u64(t, n, "grab_timeout_us", &lp->grab_timeout_us))
    return fail(err, Status::kBadFormat, "log config: grab_timeout_us is malformed");
  if (config_value(t, n, "camera_timeouts_for_fault", v, sizeof v) &&
      !config_int(t, n, "camera_timeouts_for_fault", &lp->camera_timeouts_for_fault))
    return fail(err, Status::kBadFormat, "log config: camera_timeouts_for_fault is malformed");
  if (config_value(t, n, "carry_keeps_map", v, sizeof v)) lp->carry_keeps_map = strcmp(v, "on") == 0;
  for (const EkfField& f : kEkfFields) {
    char w[64];
    if (config_value(t, n, f.key, w, sizeof w) && !config_double(t, n, f.key, &(lp->ekf.*f.field)))
      return fail(err, Status::kBadFormat, "log config: %s is malformed", f.key);
  }
  return Status::kOk;
}

Status read_safety_config(const char* t, size_t n, control::SafetyParams* sp, Error* err) {
  char v[64];
  for (const SafetyU64Field& f : kSafetyU64Fields)
    if (config_value(t, n, f.key, v, sizeof v) && !config_u64(t, n, f.key, &(sp->*f.field)))
      return fail(err, Status::kBadFormat, "log config: %s is malformed", f.key);
  double d = 0;
  if (config_value(t, n, "safety_resume_max_command_mps", v, sizeof v)) {
    if (!config_double(t, n, "safety_resume_max_command_mps", &d))
      return fail(err, Status::kBadFormat, "log config: safety_resume_max_command_mps is malformed");
    sp->resume_max_command_mps = static_cast<float>(d);
  }
  if (config_value(t, n, "safety_camera_heads", v, sizeof v) && !config_int(t, n, "safety_camera_heads", &sp->camera_heads))
    return fail(err, Status::kBadFormat, "log config: safety_camera_heads is malformed");
  return Status::kOk;
}

Status read_geometry_config(const char* t, size_t n, map::PolarGeometryParams* g, Error* err) {
  char v[64];
  for (const GeometryField& f : kGeometryFields)
    if (config_value(t, n, f.key, v, sizeof v) && !config_double(t, n, f.key, &(g->*f.field)))
      return fail(err, Status::kBadFormat, "log config: %s is malformed", f.key);
  if (config_value(t, n, "map_hyperbolic_rings", v, sizeof v) && !config_int(t, n, "map_hyperbolic_rings", &g->hyperbolic_rings))
    return fail(err, Status::kBadFormat, "log config: map_hyperbolic_rings is malformed");
  if (config_value(t, n, "map_bearing_bins", v, sizeof v) && !config_int(t, n, "map_bearing_bins", &g->bearing_bins))
    return fail(err, Status::kBadFormat, "log config: map_bearing_bins is malformed");
  return Status::kOk;
}

bool parse_run_log_settings(const char* quality, const char* sync, RunLogSettings* out) {
  if (quality != nullptr) {
    char* end = nullptr;
    const long q = strtol(quality, &end, 10);
    if (end == quality || *end != '\0' || q < 1 || q > 100) {
      fprintf(stderr, "run: --log-jpeg-quality takes 1..100, not '%s'\n", quality);
      return false;
    }
    out->jpeg_quality = static_cast<int>(q);
  }
  if (sync != nullptr) {
    if (strcmp(sync, "none") == 0) out->sync = logfmt::SyncPolicy::kNone;
    else if (strcmp(sync, "periodic") == 0) out->sync = logfmt::SyncPolicy::kPeriodic;
    else if (strcmp(sync, "record") == 0) out->sync = logfmt::SyncPolicy::kEveryRecord;
    else {
      fprintf(stderr, "run: --log-sync takes none, periodic or record, not '%s'\n", sync);
      return false;
    }
  }
  return true;
}

Status RunLogFile::open(const char* dir, const char* name, const RunConfigText& config,
                        const logfmt::LogWriterParams& wp, const char* what, Error* err) {
  if (writer_.ready()) return fail(err, Status::kInvalidArgument, "%s: open called twice", what);
  if (!config.ok()) return fail(err, Status::kInvalidArgument, "%s: the config is over %zu bytes", what,
                                RunConfigText::kCapacity);
  Status s = sim::make_dirs(dir, err);
  if (s != Status::kOk) return s;
  snprintf(path_, sizeof path_, "%s/%s", dir, name);
  if ((s = file_.create(path_, err)) != Status::kOk) return s;
  if ((s = writer_.init(&file_, wp, err)) != Status::kOk) return s;
  return writer_.append(logfmt::kConfig, 0, config.text(), config.bytes(), err);
}

Status RunLogFile::close(Error* err) {
  if (!writer_.ready()) return Status::kOk;
  return file_.close(err);
}

Status RunRecorder::open(const char* dir, const RunConfigText& config, const RunLogSettings& settings,
                         control::LoopDevices* dev, Error* err) {
  logfmt::LogWriterParams wp;
  wp.sync = settings.sync;
  Status s = log_.open(dir, kLogFileName, config, wp, "run log", err);
  if (s != Status::kOk) return s;
  logfmt::LogWriter* const w = log_.writer();
  platform::Clock* inner_clock = dev->clock;
  clock_.reset(new (std::nothrow) replay::RecordingClock(inner_clock, w));
  io_.reset(new (std::nothrow) RecordingVehicleIo(dev->io, w));
  if (!clock_ || !io_) return fail(err, Status::kOutOfMemory, "run log: no memory for the recorders");
  for (int i = 0; i < dev->head_count; ++i) {
    heads_[i].reset(new (std::nothrow) replay::RecordingStereoCamera(dev->heads[i], i, inner_clock, w));
    if (!heads_[i]) return fail(err, Status::kOutOfMemory, "run log: no memory for the recorders");
    if ((s = heads_[i]->init(dev->calib[i].width_px, dev->calib[i].height_px, settings.jpeg_quality, err)) !=
        Status::kOk)
      return s;
  }
  dev->clock = clock_.get();
  dev->io = io_.get();
  schedule_.reset(new (std::nothrow) RecordingLongRangeSchedule(w));
  if (!schedule_) return fail(err, Status::kOutOfMemory, "run log: no memory for the recorders");
  dev->schedule = schedule_.get();  // told only in threaded mode
  for (int i = 0; i < dev->head_count; ++i) dev->heads[i] = heads_[i].get();
  return Status::kOk;
}

void RunRecorder::after_step(const control::DrivingLoop& loop, const control::CycleReport& r) {
  // Threaded: the map hash is the schedule's, per adopted frame (long_range_schedule_log.h).
  if (!log_.is_open() || !r.long_range_ran || loop.params().threaded_long_range) return;
  logfmt::LogWriter& writer = *log_.writer();
  logfmt::ByteSink& sink = writer.begin(logfmt::kMapHash, r.t_us);
  logfmt::encode_map_hash(hash_long_range(loop), &sink);
  Error err;
  if (writer.commit(&err) != Status::kOk) replay::warn_log_failure(writer, err);
}

Status DeviceRecorder::open(const char* dir, const RunConfigText& config, const RunLogSettings& settings,
                            platform::Clock* stamp, Error* err) {
  if (stamp == nullptr) return fail(err, Status::kInvalidArgument, "device log: no clock");
  logfmt::LogWriterParams wp;
  wp.sync = settings.sync;
  wp.max_payload_bytes = 64u << 10;  // a serial read or a CAN frame
  stamp_ = stamp;
  return log_.open(dir, kDeviceLogFileName, config, wp, "device log", err);
}

void DeviceRecorder::wrap(platform::SerialPort** gps, platform::SerialPort** imu, platform::CanBus** can) {
  if (!log_.is_open()) return;
  logfmt::LogWriter* const w = log_.writer();
  gps_.reset(new (std::nothrow) replay::RecordingSerialPort(*gps, stamp_, w, logfmt::kGpsRead, logfmt::kGpsWrite));
  imu_.reset(new (std::nothrow) replay::RecordingSerialPort(*imu, stamp_, w, logfmt::kImuRead, logfmt::kImuWrite));
  can_.reset(new (std::nothrow) replay::RecordingCanBus(*can, stamp_, w));
  // Without memory for a decorator that device goes unrecorded; the run does not depend on it.
  if (gps_) *gps = gps_.get();
  if (imu_) *imu = imu_.get();
  if (can_) *can = can_.get();
}

Status DeviceRecorder::close(Error* err) { return log_.close(err); }

Status RunRecorder::close(Error* err) { return log_.close(err); }

}  // namespace lagr::app
