// `lagr replay DIR [--out OUT]`: reruns the controller on a log that `lagr run --log DIR` made
// (app/run_log.h, src/log/README.md). The controller is rebuilt from the log's config record
// and fed by the replay seams (platform/replay): the recorded clock, the recorded JPEG pairs,
// the recorded sensor batches. Every wheel command it sends and every map hash after a
// long-range frame is compared with the recorded one, byte for byte. It writes the live run's
// pictures (map_NNNN.png, panel_NNNN.png on the same schedule; trajectory.png with the pose
// filter's path, the truth being the simulator's) and replay.json, and ends with
//   replay: cycles=N records=N wheel_commands=N map_hashes=N schedule_events=N mismatched=N cpu_s=S stop="..."
// (a threaded robot log: schedule_events are its handoffs and adoptions, long_range_schedule_log.h)
// Exit status 0 when everything matched, 1 on a mismatch, divergence or unreadable log.
#include <sys/stat.h>
#include <time.h>

#include <cstdio>
#include <cstring>

#include "app/args.h"
#include "app/command.h"
#include "app/long_range_setup.h"
#include "app/logged_vehicle_io.h"
#include "app/long_range_schedule_log.h"
#include "app/run_log.h"
#include "app/run_pictures.h"
#include "control/driving_loop.h"
#include "control/supervisor_gate.h"
#include "core/cpu_clock.h"
#include "core/log.h"
#include "kernels/registry.h"
#include "map/polar_geometry.h"
#include "platform/linux/log_files.h"
#include "platform/replay/replay_devices.h"
#include "platform/sim/course_library.h"
#include "platform/sim/frame_files.h"
#include "platform/sim/world.h"

namespace lagr::app {
namespace {

constexpr int kMaxTrack = 1 << 16;  // filter poses kept for trajectory.png (one per cycle: 1.8 h at 10 Hz)

struct Replayed {
  uint64_t cycles = 0;
  double cpu_s = 0;
};

// The log's config as the loop's parameters and devices' calibration.
Status read_config(const replay::ReplaySource& src, control::DrivingLoopParams* lp, control::LoopDevices* dev,
                   double* goal_lat, double* goal_lon, int* seed, int* snapshots, Error* err) {
  const char* t = src.config_text();
  const size_t n = src.config_bytes();
  char v[16];
  bool ok = config_value(t, n, "long_range", v, sizeof v);
  lp->long_range = ok && strcmp(v, "on") == 0;
  ok = ok && config_double(t, n, "long_range_hz", &lp->long_range_hz) &&
       config_double(t, n, "origin_lat_deg", &lp->ekf.origin_lat_deg) &&
       config_double(t, n, "origin_lon_deg", &lp->ekf.origin_lon_deg) &&
       config_double(t, n, "origin_alt_m", &lp->ekf.origin_alt_m) && config_double(t, n, "goal_lat_deg", goal_lat) &&
       config_double(t, n, "goal_lon_deg", goal_lon) && config_int(t, n, "seed", seed) &&
       config_int(t, n, "snapshots", snapshots) && config_int(t, n, "head_count", &dev->head_count);
  if (!ok || dev->head_count < 1 || dev->head_count > control::kMaxLoopHeads)
    return fail(err, Status::kBadFormat, "log config: a loop key is missing or malformed (long_range, long_range_hz, "
                                         "origin, goal, seed, snapshots, head_count)");
  lp->ekf.has_origin = true;
  Status es = read_loop_extras(t, n, lp, err);
  if (es != Status::kOk) return es;
  for (int i = 0; i < dev->head_count; ++i) {
    Status s = config_calib(t, n, i, &dev->calib[i], err);
    if (s != Status::kOk) return s;
  }
  return Status::kOk;
}

void warn_if_other_kernels(const replay::ReplaySource& src) {
  char logged[2048], now[2048];
  if (!config_value(src.config_text(), src.config_bytes(), "kernels", logged, sizeof logged)) return;
  kernels::describe_kernels(now, sizeof now);
  for (char* p = now; *p; ++p)
    if (*p == '\n') *p = ';';
  if (strcmp(logged, now) != 0)
    LAGR_LOG_WARN("replay: the log ran other kernel variants (%s); results may differ by summation order", logged);
}

int run_replay(int argc, char** argv) {
  static const char* const kOptions[] = {"out", nullptr};
  Args args;
  if (!args.parse(argc, argv, kOptions, nullptr)) return 2;
  if (args.positional_count() != 1) {
    fprintf(stderr, "usage: lagr replay DIR [--out OUT]\n");
    return 2;
  }
  const char* dir = args.positional(0);
  char out_default[1100];
  snprintf(out_default, sizeof out_default, "%s/replay", dir);
  const char* out_dir = args.get("out", out_default);
  char path[1200];
  struct stat st;
  if (stat(dir, &st) == 0 && S_ISDIR(st.st_mode)) snprintf(path, sizeof path, "%s/%s", dir, kLogFileName);
  else snprintf(path, sizeof path, "%s", dir);

  Error err;
  static platform::linux_os::MappedFile file;
  static replay::ReplaySource src;
  if (file.open(path, &err) != Status::kOk || src.open(file.data(), file.bytes(), path, &err) != Status::kOk ||
      sim::make_dirs(out_dir, &err) != Status::kOk) {
    fprintf(stderr, "replay: %s\n", err.message);
    return 1;
  }
  static control::DrivingLoopParams lp;
  control::LoopDevices dev;
  double goal_lat = 0, goal_lon = 0;
  int seed = 1, snapshots = 10;
  if (read_config(src, &lp, &dev, &goal_lat, &goal_lon, &seed, &snapshots, &err) != Status::kOk) {
    fprintf(stderr, "replay: %s: %s\n", path, err.message);
    return 1;
  }
  warn_if_other_kernels(src);

  // The replay seams, in the same places the live run's decorators stood.
  static replay::ReplayClock clock(&src);
  static replay::ReplayStereoCamera head0(&src, 0), head1(&src, 1);
  replay::ReplayStereoCamera* heads[2] = {&head0, &head1};
  static ReplayVehicleIo io(&src);
  dev.clock = &clock;
  dev.io = &io;
  for (int i = 0; i < dev.head_count; ++i) {
    if (heads[i]->init(dev.calib[i].width_px, dev.calib[i].height_px, &err) != Status::kOk) {
      fprintf(stderr, "replay: %s\n", err.message);
      return 1;
    }
    dev.heads[i] = heads[i];
  }
  // The threaded robot loop's schedule: its worker runs inline, adopted where the log says.
  static ReplayLongRangeSchedule schedule(&src);
  if (lp.long_range && lp.threaded_long_range) dev.schedule = &schedule;
  // The controller exactly as cmd_run.cpp (or run_linux.cpp, from the keys it adds) builds it.
  control::SafetyParams sp = control::loop_safety_params(lp.alternate_heads);
  map::PolarGeometryParams gp;
  if (read_safety_config(src.config_text(), src.config_bytes(), &sp, &err) != Status::kOk ||
      read_geometry_config(src.config_text(), src.config_bytes(), &gp, &err) != Status::kOk) {
    fprintf(stderr, "replay: %s: %s\n", path, err.message);
    return 1;
  }
  static control::SupervisorGate gate(sp);
  dev.gate = &gate;
  map::PolarGeometry geometry;
  if (map::make_polar_geometry(gp, &geometry, &err) != Status::kOk) {
    fprintf(stderr, "replay: %s\n", err.message);
    return 1;
  }
  // The far field: the long-range vision on the trained DBN; its online classifier learns from
  // the stereo supervisor as the robot drives.
  control::LongRangeVisionClassifier* far = nullptr;
  if (far_field_for_driving(lp.long_range, dev.calib, dev.head_count, &far, &err) != Status::kOk) {
    fprintf(stderr, "replay: %s\n", err.message);
    return 1;
  }
  static control::DrivingLoop loop;
  if (loop.init(lp, dev, geometry, goal_lat, goal_lon, far, &err) != Status::kOk) {
    fprintf(stderr, "replay: %s\n", err.message);
    return 1;
  }

  // Pictures: the course when the log's is at hand (sim runs), else maps and panels only.
  static RunPictures pictures;
  static sim::Course course;
  static sim::SimWorld world;
  char course_name[256];
  bool have_course = config_value(src.config_text(), src.config_bytes(), "course", course_name, sizeof course_name) &&
                     sim::load_course(course_name, &course, &err) == Status::kOk &&
                     world.init(course, &err) == Status::kOk;
  if (!have_course) LAGR_LOG_INFO("replay: no course to draw the trajectory on (%s)", err.message);
  if ((have_course ? pictures.init(world, out_dir, &err) : pictures.init_without_course(out_dir, &err)) != Status::kOk) {
    fprintf(stderr, "replay: %s\n", err.message);
    return 1;
  }
  static sim::TrajectoryPoint track[kMaxTrack];
  int track_count = 0;

  // The loop, until the log runs out; the picture schedule is cmd_run.cpp's.
  static control::CycleReport rep;
  uint64_t lr_frames_at_snapshot = 0;
  int snapshot_index = 0, panel_index = 0;
  Replayed done;
  const double cpu0 = thread_cpu_ms();
  while (!src.exhausted()) {
    if (loop.step(&rep, &err) != Status::kOk) {
      fprintf(stderr, "replay: %s\n", err.message);
      break;
    }
    if (src.ended() || src.diverged()) break;  // the log ended inside this cycle: it is not compared further
    ++done.cycles;
    if (rep.long_range_ran) {
      // Threaded: the schedule checked the map hash when the frame was adopted.
      if (dev.schedule == nullptr) {
        uint8_t payload[32];
        logfmt::ByteSink sink(payload, sizeof payload);
        logfmt::encode_map_hash(hash_long_range(loop), &sink);
        logfmt::RecordView recorded;
        src.check_output(logfmt::kMapHash, payload, sink.size(), rep.t_us, 0, &recorded);
      }
      if (snapshots > 0 && loop.long_range_frames() - lr_frames_at_snapshot >= static_cast<uint64_t>(snapshots)) {
        lr_frames_at_snapshot = loop.long_range_frames();
        if (pictures.write_map_snapshot(loop, rep, snapshot_index++, &err) != Status::kOk)
          LAGR_LOG_WARN("replay: %s", err.message);
        if (panel_index < 4 && snapshot_index % 3 == 1 &&
            pictures.write_panel(loop, rep, panel_index++, &err) != Status::kOk)
          LAGR_LOG_WARN("replay: %s", err.message);
      }
    }
    if (track_count < kMaxTrack && rep.frame) {
      track[track_count].x_m = static_cast<float>(rep.pose_filter.x_m);
      track[track_count].y_m = static_cast<float>(rep.pose_filter.y_m);
      track[track_count].after_carry = rep.carried;
      ++track_count;
    }
  }
  done.cpu_s = (thread_cpu_ms() - cpu0) * 1e-3;
  if (lp.long_range && pictures.write_map_snapshot(loop, rep, snapshot_index++, &err) != Status::kOk)
    fprintf(stderr, "replay: %s\n", err.message);
  if (have_course) {
    sim::RunStats stats;
    if (pictures.write_trajectory(track, track_count, stats, &err) != Status::kOk)
      fprintf(stderr, "replay: %s\n", err.message);
  }

  const replay::OutputCheck& oc = src.outputs();
  const char* stop = src.diverged() ? src.stop_reason() : (src.torn_tail() ? "torn tail" : "end of log");
  char json[1300];
  snprintf(json, sizeof json, "%s/replay.json", out_dir);
  if (FILE* f = fopen(json, "w")) {
    fprintf(f,
            "{\n  \"log\": \"%s\",\n  \"cycles\": %llu,\n  \"records_read\": %llu,\n  \"wheel_commands_compared\": %llu,\n"
            "  \"wheel_commands_mismatched\": %llu,\n  \"map_hashes_compared\": %llu,\n  \"map_hashes_mismatched\": %llu,\n"
            "  \"schedule_events_compared\": %llu,\n  \"schedule_events_mismatched\": %llu,\n"
            "  \"outputs_after_log_end\": %llu,\n  \"first_mismatch\": \"%s\",\n  \"damaged_records\": %d,\n"
            "  \"torn_tail\": %s,\n  \"tail_offset\": %llu,\n  \"stop\": \"%s\",\n  \"cpu_s\": %.2f\n}\n",
            path, static_cast<unsigned long long>(done.cycles), static_cast<unsigned long long>(src.records_read()),
            static_cast<unsigned long long>(oc.compared_by_stream[logfmt::kWheelCommand]),
            static_cast<unsigned long long>(oc.mismatched_by_stream[logfmt::kWheelCommand]),
            static_cast<unsigned long long>(oc.compared_by_stream[logfmt::kMapHash]),
            static_cast<unsigned long long>(oc.mismatched_by_stream[logfmt::kMapHash]),
            static_cast<unsigned long long>(oc.compared_by_stream[logfmt::kLongRangeSchedule]),
            static_cast<unsigned long long>(oc.mismatched_by_stream[logfmt::kLongRangeSchedule]),
            static_cast<unsigned long long>(oc.unrecorded), oc.first_mismatch, src.damaged(),
            src.torn_tail() ? "true" : "false", static_cast<unsigned long long>(src.tail_offset()), stop, done.cpu_s);
    fclose(f);
  } else {
    fprintf(stderr, "replay: %s: cannot create\n", json);
  }
  if (src.damaged() > 0) {
    const logfmt::LogDamage& d = src.first_damage();
    printf("replay: %d damaged stretch(es) skipped, the first at offset %llu (%s)\n", src.damaged(),
           static_cast<unsigned long long>(d.offset), d.stream_known ? logfmt::stream_name(d.stream) : "unknown stream");
  }
  if (oc.mismatched) printf("replay: first mismatch: %s\n", oc.first_mismatch);
  printf("replay: cycles=%llu records=%llu wheel_commands=%llu map_hashes=%llu schedule_events=%llu mismatched=%llu "
         "cpu_s=%.2f stop=\"%s\"\n",
         static_cast<unsigned long long>(done.cycles), static_cast<unsigned long long>(src.records_read()),
         static_cast<unsigned long long>(oc.compared_by_stream[logfmt::kWheelCommand]),
         static_cast<unsigned long long>(oc.compared_by_stream[logfmt::kMapHash]),
         static_cast<unsigned long long>(oc.compared_by_stream[logfmt::kLongRangeSchedule]),
         static_cast<unsigned long long>(oc.mismatched), done.cpu_s, stop);
  return oc.mismatched == 0 && !src.diverged() ? 0 : 1;
}

}  // namespace

LAGR_COMMAND("replay", "DIR [--out OUT]",
             "rerun the controller on a recorded log and check its commands and map bit for bit", run_replay);

}  // namespace lagr::app
