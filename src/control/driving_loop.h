// The driving loop: one short-range cycle per stereo frame (10 Hz), the long-range frame at
// long_range_hz on the frames it is handed, the pose filter and the odometry frame between them,
// and the command gate last.
//
// A cycle (step()):
//   1. grab the next pair (heads alternate when alternate_heads: each head at 5 Hz, 10 Hz in all;
//      a timeout or a lost head is counted and reported to the gate);
//   2. drain the sensors up to the pair's time into the pose filter (GPS, IMU, odometry) and the
//      odometry frame (dead_reckoning.h, with the IMU's compass pulling its heading);
//   3. the goal into the odometry frame through the filter: goal_local = goal_ltp - (filter -
//      odometry) positions. A jump of that offset, or the filter relocalising from the GPS (see
//      pose_ekf.h), means the robot was carried: the odometry frame's robot is moved by the jump
//      (its heading set to the compass's), so the map stays where the world is and keeps what it
//      learned; the short-range grid is cleared and a cost-to-goal solved before the carry is
//      dropped (carry_keeps_map false: the map is cleared too);
//   4. short range: the half-resolution obstacle detector into the grid, then the planner over
//      the maneuvers against the grid and the newest published cost-to-goal (long range on) or
//      the straight line to the goal (off);
//   5. long range, when due and this head's turn (the heads take turns: at 2 Hz on 20 pairs a second
//      every due frame used to land on head 0, and the right head never reached the map; a head
//      that has not come half a period after the due time loses its turn): the long-range frame on this pair (with the short-range grid's view
//      of the 4 m round the robot as labels for the map, grid_to_map.h), its result published after one
//      long-range period (the latency the threaded robot loop has at worst); lockstep, so a run is
//      deterministic;
//   6. the command through the gate (zero while stopped, or once at the goal) to the drives.
//
// Threaded mode (params.threaded_long_range; the robot, `lagr run --platform linux`): step 5 runs
// in a worker thread that init() starts and that owns the LongRangeStage. When long range is due
// and the worker is idle, step() copies the pair (both images), pose, goal and any map reset
// (the robot was carried) into the worker's one input slot and wakes it (sem_post: never blocks);
// when the worker is still busy the frame is skipped and counted (the governor), and the next
// pair after the worker goes idle is handed over. step() never waits for the worker. The worker
// publishes the cost-to-goal and, with every frame, its ground plane and stats through lock-free
// triple buffers (latest_buffer.h); step() takes the newest at its start. Results of frames
// handed before a carry are dropped (an epoch count). The short range reads nothing of the
// worker's live state: its cost-to-goal read-out uses the loop's own copy of the geometry. The
// worker runs at nice +long_range_nice (setpriority on its thread id). Off (simulation, replay):
// lockstep as above, bit for bit deterministic.
//
// The threaded schedule (LoopDevices::schedule, for the log): which cycles handed a frame to the
// worker and which adopted a result depends on thread timing, so a recorder is told of both,
// inside step() at the point they happen: handed() right after the handoff, adopted() when a
// cycle takes a frame's report (and its field, the two together) before anything of that cycle
// uses them. By then the worker may be on the next frame, so the map is not read at adoption:
// the worker takes the schedule's frame_digest() of its own stage as each frame ends and the
// report carries it. A schedule that replays() runs no thread: a handed frame runs inline, at once, on the same
// copy of its inputs, and its result is adopted at the cycle the schedule says, so the short
// range sees what it saw live.
//
// Time is the platform's (clock->now_us()); nothing here reads another clock (cpu_ms, when set,
// only times the stages for the run's figures). Memory: init() allocates everything (threaded:
// the worker's slots too); step() never touches the heap. Thread: step() and everything else
// from one thread (the loop's); the worker is internal.
#pragma once

#include <pthread.h>
#include <semaphore.h>

#include <atomic>
#include <cstdint>

#include "control/command_gate.h"
#include "control/dead_reckoning.h"
#include "control/far_field.h"
#include "control/latest_buffer.h"
#include "control/long_range_stage.h"
#include "control/vehicle_io.h"
#include "core/camera_model.h"
#include "core/status.h"
#include "plan/cost_to_goal.h"
#include "plan/obstacle_detector.h"
#include "plan/obstacle_grid.h"
#include "plan/short_range_planner.h"
#include "plan/trajectory_set.h"
#include "platform/camera.h"
#include "platform/clock.h"
#include "pose/pose_ekf.h"

namespace lagr::control {

constexpr int kMaxLoopHeads = 2;

struct DrivingLoopParams {
  uint64_t short_period_us = 100000;  // one pair per cycle
  double long_range_hz = 2.0;         // the paper's rate
  bool long_range = true;             // off: no map, straight-line cost-to-goal (the paper's baseline)
  bool alternate_heads = true;
  uint64_t grab_timeout_us = 150000;
  int camera_timeouts_for_fault = 3;
  float goal_radius_m = 1.0f;         // the loop stops when the filter puts it this close
  float compass_tau_s = 5.0f;         // the odometry heading's pull toward the IMU's compass
  float carry_jump_m = 2.5f;          // an offset jump this large in one cycle: the robot was carried
  bool carry_keeps_map = true;        // a carry moves the robot in the map (false: clears the map)
  GridToMapParams grid_to_map;        // the short-range grid's view into the long-range map
  plan::TrajectorySetParams trajectories;
  plan::ObstacleGridParams grid;
  plan::ObstacleDetectorParams detector;
  plan::ShortRangePlannerParams planner;
  LongRangeStageParams long_range_stage;
  pose::PoseEkfParams ekf;            // has_origin must be set (the mission's frame)
  BasicSafetyParams safety;
  // Long range in its own thread, behind the governor (see the header). Off: lockstep.
  bool threaded_long_range = false;
  int long_range_nice = 10;           // threaded: the worker's nice increment (0..19) over the loop's
};

// The long range over a run (long_range_stats()).
struct LongRangeRunStats {
  uint64_t frames_run = 0;      // handed to the long range (threaded: to the worker)
  uint64_t skipped_busy = 0;    // threaded: due while the worker was still busy
  uint64_t results = 0;         // threaded: frames whose result the short range took
  uint64_t fields = 0;          // threaded: of those, with a cost-to-goal (no path: ground only)
  // Threaded: handoff to the cycle that took the result, platform clock (so in whole cycles);
  // and the frame's CPU time in the worker (0 without a cpu_ms source). Over the last
  // kMaxLatencySamples results.
  int samples = 0;
  double latency_median_ms = 0, latency_max_ms = 0;
  double worker_cpu_median_ms = 0, worker_cpu_max_ms = 0;
  int worker_nice = 0;          // threaded: the nice value the worker runs at
  bool nice_applied = false;    // setpriority succeeded
};

class DrivingLoop;

// Threaded mode's schedule at the loop's seam (see the header): the log's recorder and replay.
// Called on the loop's thread inside step(), except frame_digest().
class LongRangeSchedule {
 public:
  virtual ~LongRangeSchedule() = default;
  // Frame `frame` (1, 2, ...: long_range_frames() after the handoff) went to the worker at t_us.
  virtual void handed(uint64_t frame, uint64_t t_us) = 0;
  // At the end of every long-range frame, on the thread that ran it (the worker's, live): a
  // digest of the stage after that frame (the log's map hash). It must only read the stage.
  virtual uint64_t frame_digest(const LongRangeStage& stage) = 0;
  // A cycle took the report of frame report_frame (and the field of field_frame, 0: no new
  // field) at t_us, with that frame's digest; loop.goal_field() is already the new one.
  virtual void adopted(const DrivingLoop& loop, uint64_t report_frame, uint64_t field_frame, uint64_t digest,
                       uint64_t t_us) = 0;
  // Replay: no worker thread; the two questions below decide instead of the worker's timing.
  virtual bool replays() const { return false; }
  // Replay: is the recorded run's next event "a frame handed" here? Asked only when a frame is
  // due or owed; handed() follows when it is.
  virtual bool recorded_handed(uint64_t t_us) {
    (void)t_us;
    return false;
  }
  // Replay: is the recorded run's next event "a report adopted" here, and of which frames?
  // Asked every cycle; adopted() follows when it is.
  virtual bool recorded_adopted(uint64_t t_us, uint64_t* report_frame, uint64_t* field_frame) {
    (void)t_us;
    (void)report_frame;
    (void)field_frame;
    return false;
  }
};

struct LoopDevices {
  platform::Clock* clock = nullptr;
  platform::StereoCamera* heads[kMaxLoopHeads] = {};
  StereoCalib calib[kMaxLoopHeads];
  int head_count = 0;
  VehicleIo* io = nullptr;
  CommandGate* gate = nullptr;  // null: the loop's own BasicSafetyGate
  LongRangeSchedule* schedule = nullptr;  // threaded mode only; null: none told
};

// What one cycle did, for the run's log, pictures and tests.
struct CycleReport {
  uint64_t t_us = 0;
  int head = -1;
  bool frame = false;            // a pair arrived
  Status grab_status = Status::kOk;
  msg::Pose2D pose_local;        // odometry frame
  msg::Pose2D pose_filter;       // the EKF (local tangent plane)
  double goal_x_m = 0, goal_y_m = 0;  // odometry frame
  double goal_distance_m = 0;    // by the filter
  plan::PlanResult plan;
  msg::WheelCommand sent;
  bool gate_stopped = false;
  bool long_range_ran = false;        // a long-range frame ran (threaded: was handed to the worker)
  bool long_range_published = false;  // lockstep: published; threaded: a worker result was taken
  bool long_range_skipped = false;    // threaded: due, but the worker was busy (the governor)
  bool long_range_field = false;      // the planner steered by a cost-to-goal
  bool carried = false;
  float carry_m = 0;  // carried: how far the filter says it jumped
  bool at_goal = false;
  plan::DetectorStats detector;
  LongRangeStageStats long_range;
  double detector_ms = 0, planner_ms = 0, cycle_ms = 0;
};

class DrivingLoop {
 public:
  DrivingLoop() = default;
  ~DrivingLoop();
  DrivingLoop(const DrivingLoop&) = delete;
  DrivingLoop& operator=(const DrivingLoop&) = delete;

  // goal_lat/lon: the mission's waypoint. classifier: the far-field classifier, or null (threaded:
  // the worker calls it, and nothing else may while the loop runs).
  // @retval kOk, kInvalidArgument (params, devices, origin), kOutOfMemory, kIoError (threaded: the
  //         worker thread could not be started)
  Status init(const DrivingLoopParams& params, const LoopDevices& devices, const map::PolarGeometry& geometry,
              double goal_lat_deg, double goal_lon_deg, FarFieldClassifier* classifier, Error* err);
  // Threaded: the worker takes the clock with its next frame (it times its own thread).
  void set_cpu_clock(CpuMsFn fn) {
    cpu_ms_ = fn;
    if (!p_.threaded_long_range || !ready_) long_range_.set_cpu_clock(fn);
  }
  // Threaded: lets the worker finish the frame it is on and joins it; a frame handed but not begun,
  // and later frames, are not run. Idempotent;
  // the destructor calls it. Lockstep: nothing.
  void stop();
  // Frames run and skipped, latency. Not in the frame loop (sorts its samples).
  LongRangeRunStats long_range_stats();

  // One cycle (see the header).
  // @retval kOk (report filled), kDeviceLost (the vehicle io went away: the robot was stopped),
  //         kInvalidArgument (not initialised)
  Status step(CycleReport* report, Error* err);

  const plan::ObstacleGrid& grid() const { return grid_; }
  const plan::TrajectorySet& trajectories() const { return trajectories_; }
  // The stage itself: lockstep only (threaded: the worker's, to be read only after stop()).
  const LongRangeStage& long_range() const { return long_range_; }
  const plan::ObstacleDetector& detector() const { return detector_; }
  // The cost-to-goal the short range reads now (null before the first, or with long range off).
  const plan::CostToGoalResult* goal_field() const { return have_field_ ? &field_.front().result : nullptr; }
  const pose::PoseEkf& ekf() const { return ekf_; }
  const DrivingLoopParams& params() const { return p_; }
  CommandGate& gate() { return *gate_; }
  uint64_t long_range_frames() const { return long_range_frames_; }
  // The last pair grabbed (valid until the next step()).
  const platform::StereoFrame& last_frame() const { return frame_; }
  uint64_t cycles() const { return cycles_; }
  // Threaded: the worker is on a frame (for tests and the run's figures; nothing waits on it).
  bool long_range_busy() const { return worker_busy_.load(std::memory_order_acquire); }

  static constexpr int kMaxLatencySamples = 8192;

 private:
  // A cost-to-goal with the reset epoch of the frame it was solved on.
  struct PublishedField {
    plan::CostToGoalResult result;
    uint32_t epoch = 0;
    uint64_t frame = 0;  // threaded: the frame it was solved on
  };
  // Threaded: the worker's input slot (the loop writes it only while the worker is idle).
  struct LongRangeJob {
    int head = 0;
    ImageU8 left, right;  // the loop's copies (allocated at init)
    msg::Pose2D pose_local;
    double goal_x_m = 0, goal_y_m = 0;
    uint64_t now_us = 0;
    uint32_t epoch = 0;
    bool reset = false;  // reset the map around reset_pose first (the robot was carried)
    msg::Pose2D reset_pose;
    map::StereoPoint near_points[kMaxGridMapPoints];  // the grid's view at the handoff
    int near_count = 0;
    CpuMsFn cpu_ms = nullptr;
    uint64_t frame = 0;  // long_range_frames_ after the handoff
  };
  // Threaded: what every worker frame publishes besides the field.
  struct LongRangeReport {
    plan::GroundEstimate ground;
    LongRangeStageStats stats;
    Status status = Status::kOk;
    uint64_t handed_us = 0;
    uint32_t epoch = 0;
    uint64_t frame = 0;
    uint64_t digest = 0;  // the schedule's frame_digest (0 without a schedule)
    bool field = false;  // a cost-to-goal was published with it
  };

  void drain_sensors(uint64_t now_us, CycleReport* r);
  Status start_worker(Error* err);
  static void* worker_main(void* self);
  void worker_loop();
  // The worker's frame: in the worker, or inline when the schedule replays (publish false: the
  // field and report are held, published when the recorded schedule says they were).
  void run_job(bool publish);
  void publish_held(bool field, bool report);
  void take_worker_results(uint64_t now_us, CycleReport* r);
  void hand_to_worker(int head, const platform::StereoFrame& frame, uint64_t now_us, CycleReport* r);
  // Whether a pair of `head` may be the due long-range frame at now_us (step 5).
  bool long_range_turn(int head, uint64_t now_us) const;
  void update_goal(CycleReport* r);
  double now_ms() const { return cpu_ms_ ? cpu_ms_() : 0.0; }

  DrivingLoopParams p_;
  LoopDevices dev_;
  BasicSafetyGate own_gate_;
  CommandGate* gate_ = nullptr;
  pose::PoseEkf ekf_;
  bool ekf_started_ = false;
  double goal_ltp_x_m_ = 0, goal_ltp_y_m_ = 0;
  DeadReckoning odo_;
  bool odo_started_ = false;
  uint64_t last_imu_us_ = 0;
  map::StereoPoint near_points_[kMaxGridMapPoints];  // lockstep: the grid's view for the long range
  double compass_yaw_rad_ = 0;  // the IMU's last absolute heading
  bool have_compass_ = false;
  double offset_x_m_ = 0, offset_y_m_ = 0;  // filter - odometry positions
  bool have_offset_ = false;
  uint64_t relocalised_seen_ = 0;  // the filter's relocalisations already acted on
  plan::TrajectorySet trajectories_;
  plan::ObstacleGrid grid_;
  plan::ObstacleDetector detector_;
  plan::ShortRangePlanner planner_;
  LongRangeStage long_range_;
  PublishedField slots_[3];
  bool pending_valid_ = false;       // lockstep: solved, waiting out its latency
  uint64_t pending_publish_us_ = 0;
  LatestBuffer<PublishedField> field_;
  bool have_field_ = false;
  uint64_t next_long_range_us_ = 0;
  uint64_t long_range_period_us_ = 0;
  int long_range_head_ = 0;  // whose turn the next due long-range frame is
  uint64_t long_range_frames_ = 0;
  uint64_t cycles_ = 0;
  int next_head_ = 0;
  int consecutive_timeouts_[kMaxLoopHeads] = {};
  bool was_stopped_ = true;
  bool at_goal_ = false;
  SensorBatch batch_;
  platform::StereoFrame frame_;
  CpuMsFn cpu_ms_ = nullptr;
  bool ready_ = false;

  // Threaded mode. Loop side: everything but the atomics, the semaphore and the buffers' back
  // slots; worker side: long_range_, the buffers' back slots, and job_ while busy.
  plan::CostToGoal read_ctg_;        // the loop's copy of the cost-to-goal geometry (read-out only)
  plan::GroundEstimate ground_;      // the newest taken from the worker
  LongRangeReport report_slots_[3];
  LatestBuffer<LongRangeReport> reports_;
  LongRangeJob job_;
  ImagePool job_pool_;
  pthread_t worker_{};
  sem_t wake_{};
  bool sem_ready_ = false;
  bool worker_started_ = false;
  bool inline_worker_ = false;       // a replaying schedule: no thread, frames run in step()
  uint64_t held_frame_ = 0;          // inline: the last frame run, whose publishes may be held
  bool field_held_ = false, report_held_ = false;  // inline: not yet published (as live, not yet)
  std::atomic<bool> worker_busy_{false};  // loop sets (with the job), worker clears (after publishing)
  std::atomic<bool> worker_stop_{false};
  std::atomic<int> worker_nice_{0};
  std::atomic<bool> nice_applied_{false};
  uint32_t epoch_ = 1;               // the map's reset count; 0 marks a slot never published
  bool reset_pending_ = false;
  msg::Pose2D reset_pose_;
  bool long_range_owed_ = false;     // a due frame was skipped: hand the next pair once idle
  uint64_t skipped_busy_ = 0, results_ = 0, fields_ = 0;
  uint32_t* latency_us_ = nullptr;   // [kMaxLatencySamples], a ring
  float* worker_cpu_ms_ = nullptr;   // [kMaxLatencySamples]
  float* sort_scratch_ = nullptr;    // [kMaxLatencySamples]
  uint64_t samples_ = 0;
};

}  // namespace lagr::control
