// `lagr run [--course NAME] [--long-range on|off] [--long-range-hz HZ] [--seed N] [--out DIR]
//           [--max-time-s S] [--realtime on|off] [--log DIR [--log-jpeg-quality Q] [--log-sync none|periodic|record]]`
//   (`--platform linux --config FILE`: run_linux.h)
// Drives the simulated robot with the controller (src/control/driving_loop.h) from the course's
// start to its goal: the platform's clock, both stereo heads (platform::StereoCamera), the
// simulated sensors and drives (sim_vehicle_io.h). Lockstep and deterministic for a seed unless
// --realtime on. Prints a progress line every 10 simulated seconds and ends with
//   result: course=NAME long_range=on|off goal=reached|failed time_s=T distance_m=D interventions=N
// and writes DIR/summary.json, DIR/trajectory.png (the course from above, the driven path, the
// interventions), polar map snapshots DIR/map_NNNN.png and panels of a few frames DIR/panel_NNNN.png.
// --log records every input and command for `lagr replay` (app/run_log.h, src/log/README.md).
#include <time.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "app/args.h"
#include "app/command.h"
#include "app/long_range_setup.h"
#include "app/path_in_map.h"
#include "app/process_memory.h"
#include "app/run_far_field_score.h"
#include "app/run_log.h"
#include "app/run_linux.h"
#include "app/route_trace.h"
#include "app/run_pictures.h"
#include "app/sim_vehicle_io.h"
#include "app/truth_far_field.h"
#include "control/driving_loop.h"
#include "control/supervisor_gate.h"
#include "core/cpu_clock.h"
#include "core/log.h"
#include "io/image_file.h"
#include "map/polar_geometry.h"
#include "platform/sim/course_map.h"
#include "platform/sim/frame_files.h"
#include "platform/sim/material.h"
#include "platform/sim/sim_platform.h"

namespace lagr::app {
namespace {

constexpr uint64_t kProgressPeriodUs = 10000000;
constexpr int kMaxTimed = 8192;
constexpr uint64_t kAtGoalHoldUs = 3000000;  // the loop stopped at its goal this long: the run is over

// Medians of per-stage CPU times, in fixed arrays.
struct StageTimes {
  double v[kMaxTimed];
  int n = 0;
  void add(double ms) {
    if (n < kMaxTimed) v[n++] = ms;
  }
  double median() {
    if (n == 0) return 0;
    std::sort(v, v + n);
    return v[n / 2];
  }
  double mean() const {
    double s = 0;
    for (int i = 0; i < n; ++i) s += v[i];
    return n ? s / n : 0;
  }
};

struct RunTimes {
  StageTimes detector, planner, cycle, lr_stereo, lr_supervisor, lr_classifier, lr_map, lr_plan, lr_total;
};

// --trace 3's truth column: the world under a point of the loop's local frame, shifted by the
// filter's position error (its heading error, a few degrees, is not undone). 'O' within 0.2 m of
// a trunk, rock or fence; else the surface: g short grass, d dirt, v gravel, f forest floor,
// T tall grass, s scrub.
struct TruthAt {
  const sim::SimWorld* world;
  double dx_m, dy_m;
};

char truth_char(const void* ctx, double x_m, double y_m) {
  const TruthAt& t = *static_cast<const TruthAt*>(ctx);
  const float wx = static_cast<float>(x_m + t.dx_m), wy = static_cast<float>(y_m + t.dy_m);
  if (t.world->obstacle_clearance_m(wx, wy, 1.0f) < 0.2f) return 'O';
  static const char kSurface[] = "gdvfTs";
  const int s = static_cast<int>(t.world->terrain().surface_at(wx, wy));
  return s >= 0 && s < sim::kSurfaceCount ? kSurface[s] : '?';
}

// The reference path's samples in the planner's view: the published field's cells.
struct FieldView {
  const plan::CostToGoal* ctg;
  const plan::CostToGoalResult* field;
};

PathSampleView field_view(const void* ctx, double x_m, double y_m) {
  const FieldView& v = *static_cast<const FieldView*>(ctx);
  PathSampleView s;
  const int c = v.ctg->cell_of_point(*v.field, x_m, y_m);
  if (c < 0) return s;
  const uint8_t m = v.field->map_cost[c];
  s.on_map = true;
  s.lethal = m == map::kCostLethal;
  s.unknown = m == map::kCostUnknown;
  s.factor = s.lethal ? 0.0f : v.ctg->factor_in(*v.field, c);
  return s;
}

int run_run(int argc, char** argv) {
  static const char* const kOptions[] = {"course", "long-range", "long-range-hz", "seed", "out", "max-time-s",
                                         "realtime", "snapshots", "trace", "log", "log-jpeg-quality", "log-sync",
                                         "platform", "config", "far-field", nullptr};
  Args args;
  if (!args.parse(argc, argv, kOptions, nullptr)) return 2;
  const char* platform = args.get("platform", "sim");
  if (strcmp(platform, "linux") == 0 && args.positional_count() == 0) return run_on_linux(args);
  if (strcmp(platform, "sim") != 0) {
    fprintf(stderr, "run: --platform takes sim or linux, not '%s'\n", platform);
    return 2;
  }
  if (args.positional_count() != 0) {
    fprintf(stderr, "usage: lagr run [--course NAME] [--long-range on|off] [--long-range-hz HZ] [--seed N] [--out DIR]\n"
                    "                [--max-time-s S] [--realtime on|off] [--snapshots K] [--trace 1|2|3]\n"
                    "                [--far-field learned|truth|truth-dense]\n");
    return 2;
  }
  int seed = 1, snapshots = 10, trace = 0;
  double lr_hz = 2.0, max_time_s = 300.0;
  bool long_range = true, realtime = false;
  if (!args.get_int("seed", 1, &seed) || !args.get_double("long-range-hz", 2.0, &lr_hz) ||
      !args.get_double("max-time-s", 300.0, &max_time_s) || !args.get_int("snapshots", 10, &snapshots) || !args.get_int("trace", 0, &trace) ||
      !args.get_on_off("long-range", true, &long_range) || !args.get_on_off("realtime", false, &realtime)) {
    return 2;
  }
  // The far field the map gets: the learned one, or the world's truth (a diagnostic: truth_far_field.h).
  const char* far_field_name = args.get("far-field", "learned");
  const bool truth_far = strcmp(far_field_name, "truth") == 0, truth_dense = strcmp(far_field_name, "truth-dense") == 0;
  const bool truth = truth_far || truth_dense;
  if (!truth && strcmp(far_field_name, "learned") != 0) {
    fprintf(stderr, "run: --far-field takes learned, truth or truth-dense, not '%s'\n", far_field_name);
    return 2;
  }
  if (truth && !long_range) {
    fprintf(stderr, "run: --far-field %s needs --long-range on (it rewrites the long range's map points)\n",
            far_field_name);
    return 2;
  }
  if (truth && args.get("log") != nullptr) {
    fprintf(stderr, "run: --far-field %s cannot be logged: a replay has no world to take the truth from\n",
            far_field_name);
    return 2;
  }
  if (!(lr_hz > 0 && lr_hz <= 50) || !(max_time_s >= 1 && max_time_s <= 36000) || snapshots < 0) {
    fprintf(stderr, "run: --long-range-hz must be in (0, 50], --max-time-s in [1, 36000], --snapshots >= 0\n");
    return 2;
  }
  const char* out_dir = args.get("out", "out");
  Error err;
  if (sim::make_dirs(out_dir, &err) != Status::kOk) {
    fprintf(stderr, "run: %s\n", err.message);
    return 1;
  }

  // Resident memory at the start-up checkpoints, for the `memory:` line and summary.json.
  const ProcessMemory mem_start = process_memory();
  sim::SimPlatformConfig scfg;
  scfg.course = args.get("course", "wooded-path");
  scfg.robot.seed = static_cast<uint64_t>(seed);
  scfg.realtime = realtime;
  static sim::SimPlatform sp;
  if (sp.init(scfg, &err) != Status::kOk) {
    fprintf(stderr, "run: %s\n", err.message);
    return 1;
  }
  const ProcessMemory mem_sim = process_memory();
  sim::SimRobot& robot = sp.robot();
  const sim::Course& course = sp.world().course();
  static SimVehicleIo io(&robot);

  control::LoopDevices dev;
  dev.clock = sp.platform().clock;
  dev.head_count = 2;
  for (int i = 0; i < 2; ++i) {
    dev.heads[i] = sp.platform().heads[i];
    dev.calib[i] = sp.head(i).calib();
  }
  dev.io = &io;
  static control::SupervisorGate gate(control::loop_safety_params(true));
  dev.gate = &gate;

  static control::DrivingLoopParams lp;
  lp.long_range = long_range;
  lp.long_range_hz = lr_hz;
  lp.ekf.has_origin = true;
  lp.ekf.origin_lat_deg = course.origin_lat_deg;
  lp.ekf.origin_lon_deg = course.origin_lon_deg;
  lp.ekf.origin_alt_m = course.origin_alt_m;
  double goal_lat = 0, goal_lon = 0;
  robot.local_frame().to_geodetic(course.goal_x_m, course.goal_y_m, &goal_lat, &goal_lon);
  map::PolarGeometry geometry;
  if (map::make_polar_geometry(map::PolarGeometryParams(), &geometry, &err) != Status::kOk) {
    fprintf(stderr, "run: %s\n", err.message);
    return 1;
  }
  // The far field: the long-range vision on the trained DBN; its online classifier learns from
  // the stereo supervisor as the robot drives.
  control::LongRangeVisionClassifier* far = nullptr;
  static RunFarFieldScore far_score;
  static PathInMap path_in_map;  // how the planner sees the course's reference path
  path_in_map.init(course.shape_points(course.reference_shape()), course.reference_shape().point_count);
  if (far_field_for_driving(long_range, dev.calib, dev.head_count, &far, &err) != Status::kOk ||
      (far != nullptr && far_score.init(*far, dev.head_count, dev.calib, &err) != Status::kOk)) {
    fprintf(stderr, "run: %s\n", err.message);
    return 1;
  }
  const ProcessMemory mem_far = process_memory();
  static RunRecorder recorder;
  if (args.get("log") != nullptr) {
    static RunConfigText config;
    RunLogSettings log_settings;
    config.add("platform", "sim");
    config.add("course", "%s", scfg.course);
    config.add("seed", "%d", seed);
    config.add("snapshots", "%d", snapshots);
    add_loop_config(lp, dev, goal_lat, goal_lon, &config);
    if (!parse_run_log_settings(args.get("log-jpeg-quality"), args.get("log-sync"), &log_settings)) return 2;
    if (recorder.open(args.get("log"), config, log_settings, &dev, &err) != Status::kOk) {
      fprintf(stderr, "run: %s\n", err.message);
      return 1;
    }
  }
  static TruthFarField truth_field;
  control::FarFieldClassifier* map_far = far;
  if (far != nullptr && truth) {
    truth_field.init(far, &sp.world(), &robot.truth(),
                     truth_dense ? TruthFarFieldMode::kDense : TruthFarFieldMode::kAtClassifierPoints);
    map_far = &truth_field;
    printf("run: the far field's map points carry the world's truth (--far-field %s): a diagnostic\n", far_field_name);
  }
  static control::DrivingLoop loop;
  if (loop.init(lp, dev, geometry, goal_lat, goal_lon, map_far, &err) != Status::kOk) {
    fprintf(stderr, "run: %s\n", err.message);
    return 1;
  }
  loop.set_cpu_clock(thread_cpu_ms);
  static RunPictures pictures;
  if (pictures.init(sp.world(), out_dir, &err) != Status::kOk) {
    fprintf(stderr, "run: %s\n", err.message);
    return 1;
  }

  const ProcessMemory mem_init = process_memory();
  static RunTimes times;
  long far_scored = 0, far_correct = 0, far_points = 0;
  const uint64_t end_us = static_cast<uint64_t>(max_time_s * 1e6);
  uint64_t next_progress_us = kProgressPeriodUs;
  uint64_t at_goal_since_us = 0;
  uint64_t lr_frames_at_snapshot = 0;
  int snapshot_index = 0, panel_index = 0;
  const double wall0 = thread_cpu_ms();
  static control::CycleReport rep;
  printf("run: course=%s long_range=%s long_range_hz=%.2f seed=%d\n", course.name, long_range ? "on" : "off", lr_hz,
         seed);
  while (sp.clock().now_us() < end_us && !robot.stats().reached_goal) {
    if (loop.step(&rep, &err) != Status::kOk) {
      fprintf(stderr, "run: %s\n", err.message);
      break;
    }
    pictures.note_cycle(rep);
    recorder.after_step(loop, rep);
    if (trace >= 2 && rep.frame) {
      // The grid ahead as text: rows = lateral offset (left on top), columns = 0.2 m ahead.
      const double c = std::cos(rep.pose_local.yaw_rad), sn = std::sin(rep.pose_local.yaw_rad);
      for (double lat = 1.4; lat >= -1.41; lat -= 0.2) {
        printf("grid %+.1f ", lat);
        for (double ah = 0.0; ah < 5.01; ah += 0.2) {
          const double wx = rep.pose_local.x_m + c * ah - sn * lat, wy = rep.pose_local.y_m + sn * ah + c * lat;
          const float h = loop.grid().height_m(wx, wy, rep.t_us);
          printf("%c", h < 0 ? '.' : (h < 0.1 ? '_' : (h < 0.25 ? '-' : (h < 0.5 ? 'o' : 'O'))));
        }
        printf("\n");
      }
    }
    if (trace) {
      const plan::Trajectory& t = loop.trajectories().trajectory(rep.plan.index);
      printf("trace t=%.1f head=%d frame=%d pose=(%.2f,%.2f,%.0fdeg) truth=(%.2f,%.2f,%.0fdeg) goal=(%.1f,%.1f) "
             "wheels=(%.2f,%.2f) sent=(%.2f,%.2f) free=%d total=%.2f goal_m=%.2f obst=%.2f near=%.2f map=%.2f "
             "stopped=%d valid_px=%d straight=%d\n",
             rep.t_us * 1e-6, rep.head, rep.frame, rep.pose_local.x_m, rep.pose_local.y_m,
             rep.pose_local.yaw_rad * 57.3, robot.truth().x_m, robot.truth().y_m, robot.truth().yaw_rad * 57.3,
             rep.goal_x_m, rep.goal_y_m, t.left_mps, t.right_mps, rep.sent.left_mps, rep.sent.right_mps,
             rep.plan.collision_free, rep.plan.score.total, rep.plan.score.goal_m, rep.plan.score.obstacle,
             rep.plan.score.near_miss, rep.plan.score.map, rep.gate_stopped, rep.detector.valid_px,
             rep.plan.straight_line_fallback);
    }
    if (trace && rep.long_range_ran) print_route_trace(loop, rep);
    // The world under a point of the loop's local frame is this far off (the filter's error).
    const double shift_x = robot.truth().x_m - rep.pose_local.x_m, shift_y = robot.truth().y_m - rep.pose_local.y_m;
    if (rep.long_range_ran && loop.goal_field() != nullptr) {
      const FieldView view{&loop.long_range().cost_to_goal(), loop.goal_field()};
      path_in_map.add_frame(robot.truth().x_m, robot.truth().y_m, shift_x, shift_y, field_view, &view);
    }
    if (trace >= 3 && rep.long_range_ran) {
      const TruthAt at{&sp.world(), shift_x, shift_y};
      print_map_trace(loop, rep, truth_char, &at);
    }
    if (rep.frame) {
      times.detector.add(rep.detector_ms);
      times.planner.add(rep.planner_ms);
      times.cycle.add(rep.cycle_ms);
    }
    if (rep.long_range_ran) {
      times.lr_stereo.add(rep.long_range.stereo_ms);
      times.lr_supervisor.add(rep.long_range.supervisor_ms);
      times.lr_classifier.add(rep.long_range.classifier_ms);
      times.lr_map.add(rep.long_range.map_ms);
      times.lr_plan.add(rep.long_range.plan_ms);
      times.lr_total.add(rep.long_range.total_ms);
      // Scored against the truth of the rendered frame this cycle grabbed (valid until the next grab).
      if (far != nullptr &&
          far_score.add(loop, *far, rep.pose_filter, sp.head(far->last_head()).truth().classes, &err) != Status::kOk)
        LAGR_LOG_WARN("run: far-field score: %s", err.message);
      far_scored += rep.long_range.far.scored;
      far_correct += rep.long_range.far.correct;
      far_points += rep.long_range.far_points_in_map;
      // A map snapshot every `snapshots` long-range frames, and the panels of the first few.
      if (snapshots > 0 && loop.long_range_frames() - lr_frames_at_snapshot >= static_cast<uint64_t>(snapshots)) {
        lr_frames_at_snapshot = loop.long_range_frames();
        if (pictures.write_map_snapshot(loop, rep, snapshot_index++, &err) != Status::kOk)
          LAGR_LOG_WARN("run: %s", err.message);
        if (panel_index < 4 && snapshot_index % 3 == 1 &&
            pictures.write_panel(loop, rep, sp.head(rep.head), panel_index++, &err) != Status::kOk)
          LAGR_LOG_WARN("run: %s", err.message);
      }
    }
    if (rep.t_us >= next_progress_us) {
      next_progress_us += kProgressPeriodUs;
      const sim::RunStats& st = robot.stats();
      printf("t=%5.0f s  pos=(%6.1f, %6.1f)  to_goal=%5.1f m  speed=%4.2f m/s  driven=%6.1f m  interventions=%d  "
             "lr_frames=%llu%s\n",
             rep.t_us * 1e-6, robot.truth().x_m, robot.truth().y_m,
             std::hypot(course.goal_x_m - robot.truth().x_m, course.goal_y_m - robot.truth().y_m),
             robot.truth().speed_mps, st.distance_m, st.interventions,
             static_cast<unsigned long long>(loop.long_range_frames()), rep.gate_stopped ? "  (stopped)" : "");
      fflush(stdout);
    }
    if (rep.at_goal) {
      if (at_goal_since_us == 0) at_goal_since_us = rep.t_us;
      if (rep.t_us - at_goal_since_us > kAtGoalHoldUs) break;
    }
  }
  const double run_cpu_s = (thread_cpu_ms() - wall0) * 1e-3;
  if (recorder.file().is_open()) {
    if (recorder.close(&err) != Status::kOk) fprintf(stderr, "run: %s\n", err.message);
    printf("log: %s: %llu records, %.1f MB\n", recorder.file().path(), static_cast<unsigned long long>(recorder.file().stats().records),
           recorder.file().stats().bytes * 1e-6);
  }
  const sim::RunStats& st = robot.stats();
  const bool reached = st.reached_goal;
  const double time_s = reached ? st.goal_time_us * 1e-6 : st.time_us * 1e-6;
  const double remaining_m = std::hypot(course.goal_x_m - robot.truth().x_m, course.goal_y_m - robot.truth().y_m);

  if (pictures.write_trajectory(robot, &err) != Status::kOk) fprintf(stderr, "run: %s\n", err.message);
  if (long_range && pictures.write_map_snapshot(loop, rep, snapshot_index++, &err) != Status::kOk)
    fprintf(stderr, "run: %s\n", err.message);

  // VmHWM, not getrusage's ru_maxrss: the latter keeps the peak of whatever process exec'd us.
  const ProcessMemory mem_end = process_memory();
  const double lr_ms = times.lr_total.median();
  char path[1200];
  snprintf(path, sizeof path, "%s/summary.json", out_dir);
  FILE* f = fopen(path, "w");
  if (f == nullptr) {
    fprintf(stderr, "run: %s: cannot create\n", path);
    return 1;
  }
  fprintf(f,
          "{\n  \"course\": \"%s\",\n  \"long_range\": \"%s\",\n  \"seed\": %d,\n  \"goal\": \"%s\",\n"
          "  \"time_s\": %.2f,\n  \"distance_m\": %.2f,\n  \"remaining_m\": %.2f,\n  \"interventions\": %d,\n  \"collisions\": %d,\n"
          "  \"stuck\": %d,\n  \"long_range_hz_set\": %.3f,\n  \"long_range_frames\": %llu,\n"
          "  \"long_range_rate_hz\": %.3f,\n  \"long_range_rate_possible_hz\": %.2f,\n"
          "  \"far_field_classifier\": \"%s\",\n  \"self_scored_accuracy\": %.4f,\n  \"self_scored_windows\": %ld,\n"
          "  \"far_points_in_map\": %ld,\n"
          "  \"ms_per_stage\": {\"short_range_detector\": %.3f, \"short_range_planner\": %.3f, \"short_range_cycle\": %.3f,"
          " \"long_range_stereo\": %.3f, \"long_range_supervisor\": %.3f, \"long_range_classifier\": %.3f,"
          " \"long_range_map\": %.3f, \"long_range_dijkstra\": %.3f, \"long_range_frame\": %.3f},\n"
          "  \"cycles\": %llu,\n  \"cpu_s\": %.1f,\n  \"sim_world_mib\": %.1f,\n  \"peak_rss_mib\": %.1f,\n"
          "  \"memory_mib\": {\"simulator\": %.1f, \"far_field\": %.1f, \"loop_and_pictures\": %.1f, \"running\": %.1f},\n"
          "  \"far_field\": ",
          course.name, long_range ? "on" : "off", seed, reached ? "reached" : "failed", time_s, st.distance_m,
          remaining_m, st.interventions, st.collisions, st.stuck, lr_hz, static_cast<unsigned long long>(loop.long_range_frames()),
          time_s > 0 ? loop.long_range_frames() / (st.time_us * 1e-6) : 0.0, lr_ms > 0 ? 1000.0 / lr_ms : 0.0,
          !long_range ? "none"
          : truth_far ? "truth at the long-range vision's points (diagnostic)"
          : truth_dense ? "truth, dense to 80 m (diagnostic)"
                      : "long-range vision (trained conv filters, online classifier)",
          far_scored ? static_cast<double>(far_correct) / far_scored : 0.0, far_scored, far_points, times.detector.median(), times.planner.median(),
          times.cycle.median(), times.lr_stereo.median(), times.lr_supervisor.median(), times.lr_classifier.median(),
          times.lr_map.median(), times.lr_plan.median(), lr_ms, static_cast<unsigned long long>(loop.cycles()),
          run_cpu_s, sp.world().bytes() / 1048576.0, mem_end.peak_mib, mem_sim.rss_mib - mem_start.rss_mib,
          mem_far.rss_mib - mem_sim.rss_mib, mem_init.rss_mib - mem_far.rss_mib, mem_end.peak_mib - mem_init.rss_mib);
  // By band against the renderer's truth (learned, colour histograms, raw YUV) and self-scored.
  if (far == nullptr) {
    fputs("null", f);
  } else if (far_score.write_json(f, &err) != Status::kOk) {
    fputs("null", f);
    fprintf(stderr, "run: summary.json: %s\n", err.message);
  }
  fputs(",\n  \"reference_path_in_map\": ", f);
  if (long_range) {
    path_in_map.write_json(f);
  } else {
    fputs("null", f);
  }
  fputs("\n}\n", f);
  fclose(f);
  // Where the peak went: the binary's start, the simulated world and cameras, the far field, the
  // driving loop with the run's pictures and log, and what running added (all resident MiB).
  printf("memory: peak_rss_mib=%.1f start=%.1f simulator=%.1f far_field=%.1f loop_and_pictures=%.1f running=%.1f\n",
         mem_end.peak_mib, mem_start.rss_mib, mem_sim.rss_mib - mem_start.rss_mib, mem_far.rss_mib - mem_sim.rss_mib,
         mem_init.rss_mib - mem_far.rss_mib, mem_end.peak_mib - mem_init.rss_mib);
  if (long_range) path_in_map.print_line(stdout);
  printf("result: course=%s long_range=%s goal=%s time_s=%.1f distance_m=%.1f interventions=%d\n", course.name,
         long_range ? "on" : "off", reached ? "reached" : "failed", time_s, st.distance_m, st.interventions);
  return reached ? 0 : 1;
}

}  // namespace

LAGR_COMMAND("run",
             "[--course NAME] [--long-range on|off] [--long-range-hz HZ] [--seed N] [--out DIR] [--max-time-s S] "
             "[--realtime on|off] [--log DIR] | --platform linux --config FILE [--log DIR]",
             "drive the simulated robot (or, --platform linux, the devices a configuration names) to the course's goal with the controller (default wooded-path, out/)",
             run_run);

}  // namespace lagr::app
