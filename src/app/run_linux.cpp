#include "app/run_linux.h"

#include <signal.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>

#include "app/linux_platform.h"
#include "app/long_range_setup.h"
#include "app/process_memory.h"
#include "app/run_log.h"
#include "control/driving_loop.h"
#include "control/supervisor_gate.h"
#include "core/cpu_clock.h"
#include "core/log.h"
#include "map/polar_geometry.h"

namespace lagr::app {
namespace {

constexpr uint64_t kCyclePeriodUs = 100000;    // 10 Hz, the loop's rhythm
constexpr uint64_t kGrabWaitUs = 60000;         // leaves the cycle time to plan in
constexpr uint64_t kProgressPeriodUs = 10000000;
constexpr uint64_t kAtGoalHoldUs = 3000000;    // stopped at the goal this long: the run is over
constexpr int kMaxLatencies = 16384;

volatile sig_atomic_t g_quit = 0;
void on_signal(int) { g_quit = 1; }

struct Latencies {
  uint32_t ms_x100[kMaxLatencies];
  int n = 0;
  void add(uint64_t us) {
    if (n < kMaxLatencies) ms_x100[n++] = static_cast<uint32_t>(us / 10);
  }
  double quantile(double q) {
    if (n == 0) return 0;
    std::sort(ms_x100, ms_x100 + n);
    return ms_x100[std::min(n - 1, static_cast<int>(q * n))] / 100.0;
  }
};

}  // namespace

int run_on_linux(const Args& args) {
  const char* config = args.get("config");
  if (config == nullptr) {
    fprintf(stderr, "run: --platform linux needs --config FILE\n");
    return 2;
  }
  int seed = 1;
  double lr_hz = 2.0, max_time_s = 300.0;
  bool long_range = true;
  if (!args.get_int("seed", 1, &seed) || !args.get_double("long-range-hz", 2.0, &lr_hz) ||
      !args.get_double("max-time-s", 300.0, &max_time_s) || !args.get_on_off("long-range", true, &long_range))
    return 2;
  if (!(lr_hz > 0 && lr_hz <= 50) || !(max_time_s >= 1 && max_time_s <= 36000)) {
    fprintf(stderr, "run: --long-range-hz must be in (0, 50], --max-time-s in [1, 36000]\n");
    return 2;
  }
  const char* label = args.get("course", "mission");
  // A peer that goes away (a socket's other end) must be an error value, not a signal.
  signal(SIGPIPE, SIG_IGN);
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);

  // --log DIR: the loop's inputs, outputs and schedule in DIR/lagr.log; the device thread's
  // serial bytes and CAN frames in DIR/devices.log (run_log.h).
  const char* log_dir = args.get("log");
  RunLogSettings log_settings;
  if (!parse_run_log_settings(args.get("log-jpeg-quality"), args.get("log-sync"), &log_settings)) return 2;
  Error err;
  static DeviceRecorder device_log;
  static LinuxRobot robot;
  if (log_dir != nullptr) {
    RunConfigText dc;
    dc.add("platform", "linux");
    dc.add("log", "devices");
    dc.add("config", "%s", config);
    dc.add("course", "%s", label);
    if (device_log.open(log_dir, dc, log_settings, &robot.clock(), &err) != Status::kOk) {
      fprintf(stderr, "run: %s\n", err.message);
      return 1;
    }
  }
  if (robot.init(config, &err, log_dir != nullptr ? &device_log : nullptr) != Status::kOk) {
    fprintf(stderr, "run: %s\n", err.message);
    return 1;
  }
  control::LoopDevices dev = robot.loop_devices();
  const bool alternate = dev.head_count == 2;
  // The cameras' rhythm sets the watchdogs: a head delivers every head_period_us.
  const uint64_t head_period_us = 1000000u / static_cast<uint64_t>(robot.camera_fps());
  control::SafetyParams sp = control::loop_safety_params(alternate);
  sp.camera_timeout_us = std::max<uint64_t>(sp.camera_timeout_us, head_period_us * 3);
  static control::SupervisorGate gate(sp);
  dev.gate = &gate;

  static control::DrivingLoopParams lp;
  lp.long_range = long_range;
  lp.long_range_hz = lr_hz;
  lp.alternate_heads = alternate;
  lp.ekf = robot.pose_params();
  // On the robot the long range runs in its own thread behind the governor: a slow long-range
  // frame is skipped, never waited for, so the short range and the watchdogs keep 10 Hz.
  lp.threaded_long_range = true;
  // The cycle keeps 10 Hz on the real clock whatever the cameras' rate: a grab waits at most
  // kGrabWaitUs (a pair queued since the last grab of that head is taken at once), and a head
  // counts as lost after the grabs that fall inside two of its periods come back empty (the
  // gate's own camera watchdog, in time, is the stop that matters).
  lp.grab_timeout_us = kGrabWaitUs;
  const uint64_t grabs_per_head_period = head_period_us * (alternate ? 1 : 2) / (kCyclePeriodUs * (alternate ? 2 : 1)) + 1;
  lp.camera_timeouts_for_fault = static_cast<int>(std::max<uint64_t>(3, 2 * grabs_per_head_period + 1));
  map::PolarGeometry geometry;
  if (map::make_polar_geometry(robot.geometry_params(), &geometry, &err) != Status::kOk) {
    fprintf(stderr, "run: %s\n", err.message);
    return 1;
  }
  // The far field: the long-range vision on the trained DBN; its online classifier learns from
  // the stereo supervisor as the robot drives.
  control::LongRangeVisionClassifier* far = nullptr;
  if (far_field_for_driving(long_range, dev.calib, dev.head_count, &far, &err) != Status::kOk) {
    fprintf(stderr, "run: %s\n", err.message);
    return 1;
  }
  static RunRecorder recorder;
  if (log_dir != nullptr) {
    RunConfigText rc;
    rc.add("platform", "linux");
    rc.add("config", "%s", config);
    rc.add("course", "%s", label);
    rc.add("seed", "%d", seed);
    rc.add("snapshots", "%d", 0);  // the robot writes no pictures
    add_loop_config(lp, dev, robot.goal_lat_deg(), robot.goal_lon_deg(), &rc);
    add_safety_config(sp, &rc);
    add_geometry_config(robot.geometry_params(), &rc);
    if (recorder.open(log_dir, rc, log_settings, &dev, &err) != Status::kOk) {
      fprintf(stderr, "run: %s\n", err.message);
      return 1;
    }
  }
  static control::DrivingLoop loop;
  loop.set_cpu_clock(thread_cpu_ms);  // each thread's CPU time: the worker's frames are timed in the worker
  if (loop.init(lp, dev, geometry, robot.goal_lat_deg(), robot.goal_lon_deg(), far, &err) != Status::kOk) {
    fprintf(stderr, "run: %s\n", err.message);
    return 1;
  }
  printf("run: platform=linux config=%s course=%s long_range=%s heads=%d camera_fps=%d\n", config, label,
         long_range ? "on" : "off", dev.head_count, robot.camera_fps());
  fflush(stdout);

  platform::Clock& clock = robot.clock();
  static control::CycleReport rep;
  static Latencies latencies;
  const uint64_t start_us = clock.now_us();
  const uint64_t end_us = start_us + static_cast<uint64_t>(max_time_s * 1e6);
  uint64_t next_cycle_us = start_us, next_progress_us = start_us + kProgressPeriodUs;
  uint64_t at_goal_since_us = 0, goal_time_us = 0;
  double distance_m = 0, last_x = 0, last_y = 0;
  bool have_last = false;
  int interventions = 0;
  uint64_t frames = 0, stopped_cycles = 0;
  while (!g_quit && clock.now_us() < end_us) {
    clock.sleep_until_us(next_cycle_us);
    next_cycle_us += kCyclePeriodUs;
    if (clock.now_us() > next_cycle_us) next_cycle_us = clock.now_us();  // late: no catching up in bursts
    if (loop.step(&rep, &err) != Status::kOk) {
      fprintf(stderr, "run: %s\n", err.message);
      break;
    }
    recorder.after_step(loop, rep);
    if (rep.frame) {
      ++frames;
      const platform::linux_os::SocketStereoCamera* sc = robot.socket_head(rep.head);
      if (sc) latencies.add(sc->stats().last_latency_us);
    }
    if (rep.gate_stopped) ++stopped_cycles;
    if (rep.carried) ++interventions;
    if (have_last && !rep.carried) distance_m += std::hypot(rep.pose_local.x_m - last_x, rep.pose_local.y_m - last_y);
    last_x = rep.pose_local.x_m;
    last_y = rep.pose_local.y_m;
    have_last = true;
    if (rep.t_us >= next_progress_us) {
      next_progress_us += kProgressPeriodUs;
      printf("t=%5.0f s  pos=(%6.1f, %6.1f)  to_goal=%5.1f m  speed=%4.2f m/s  driven=%6.1f m  frames=%llu  "
             "lr_frames=%llu%s\n",
             (rep.t_us - start_us) * 1e-6, rep.pose_filter.x_m, rep.pose_filter.y_m, rep.goal_distance_m,
             rep.pose_local.speed_mps, distance_m, static_cast<unsigned long long>(frames),
             static_cast<unsigned long long>(loop.long_range_frames()), rep.gate_stopped ? "  (stopped)" : "");
      fflush(stdout);
    }
    if (rep.at_goal) {
      if (at_goal_since_us == 0) at_goal_since_us = goal_time_us = rep.t_us;
      if (rep.t_us - at_goal_since_us > kAtGoalHoldUs) break;
    }
  }
  loop.stop();
  robot.shutdown();
  if (recorder.file().is_open()) {
    if (recorder.close(&err) != Status::kOk) fprintf(stderr, "run: %s\n", err.message);
    if (device_log.close(&err) != Status::kOk) fprintf(stderr, "run: %s\n", err.message);
    printf("log: %s: %llu records, %.1f MB; %s: %llu records, %.1f MB\n", recorder.file().path(),
           static_cast<unsigned long long>(recorder.file().stats().records), recorder.file().stats().bytes * 1e-6,
           device_log.file().path(), static_cast<unsigned long long>(device_log.file().stats().records),
           device_log.file().stats().bytes * 1e-6);
  }
  const LinuxVehicleIoStats vs = robot.vehicle().stats();
  const bool reached = goal_time_us != 0;
  const double time_s = ((reached ? goal_time_us : clock.now_us()) - start_us) * 1e-6;
  printf("vehicle: gps_fixes=%llu imu_samples=%llu odometry=%llu bus_steps=%llu stale_commands=%llu "
         "worst_tick_late_ms=%.1f cycles=%llu frames=%llu stopped_cycles=%llu\n",
         static_cast<unsigned long long>(vs.gps_fixes), static_cast<unsigned long long>(vs.imu_samples),
         static_cast<unsigned long long>(vs.odometry), static_cast<unsigned long long>(vs.bus_steps),
         static_cast<unsigned long long>(vs.stale_commands), vs.worst_tick_late_us / 1e3,
         static_cast<unsigned long long>(loop.cycles()), static_cast<unsigned long long>(frames),
         static_cast<unsigned long long>(stopped_cycles));
  if (latencies.n > 0) {
    printf("latency: pairs=%d exposure_to_decoded_ms median=%.1f p90=%.1f max=%.1f\n", latencies.n,
           latencies.quantile(0.5), latencies.quantile(0.9), latencies.quantile(1.0));
  }
  if (long_range) {
    const control::LongRangeRunStats ls = loop.long_range_stats();
    printf("long_range: threaded=on frames_run=%llu skipped_busy=%llu results=%llu fields=%llu "
           "latency_ms median=%.0f max=%.0f worker_cpu_ms median=%.1f max=%.1f worker_nice=%d%s\n",
           static_cast<unsigned long long>(ls.frames_run), static_cast<unsigned long long>(ls.skipped_busy),
           static_cast<unsigned long long>(ls.results), static_cast<unsigned long long>(ls.fields),
           ls.latency_median_ms, ls.latency_max_ms, ls.worker_cpu_median_ms, ls.worker_cpu_max_ms, ls.worker_nice,
           ls.nice_applied ? "" : " (setpriority refused)");
  }
  // The controller's whole footprint on the robot (no simulated world in this process): VmHWM,
  // which, unlike ru_maxrss, does not keep the peak of a process that exec'd us.
  printf("memory: peak_rss_mib=%.1f\n", process_memory().peak_mib);
  printf("result: course=%s long_range=%s goal=%s time_s=%.1f distance_m=%.1f interventions=%d\n", label,
         long_range ? "on" : "off", reached ? "reached" : "failed", time_s, distance_m, interventions);
  fflush(stdout);
  return reached ? 0 : 1;
}

}  // namespace lagr::app
