#include "control/driving_loop.h"

#include <errno.h>
#include <sys/resource.h>
#include <sys/syscall.h>
#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "core/log.h"
#include "pose/local_tangent_plane.h"

namespace lagr::control {
namespace {

constexpr double kCompassInitSigmaRad = 0.1;
constexpr double kFilterHeadingResetRad = 0.35;  // the filter's heading this far from the compass: restart it

}  // namespace

DrivingLoop::~DrivingLoop() {
  stop();
  if (sem_ready_) sem_destroy(&wake_);
  for (auto& s : slots_) plan::CostToGoal::release(&s.result);
}

Status DrivingLoop::init(const DrivingLoopParams& p, const LoopDevices& d, const map::PolarGeometry& geometry,
                         double goal_lat_deg, double goal_lon_deg, FarFieldClassifier* classifier, Error* err) {
  if (ready_) return fail(err, Status::kInvalidArgument, "driving loop: init called twice");
  if (d.clock == nullptr || d.io == nullptr || d.head_count < 1 || d.head_count > kMaxLoopHeads)
    return fail(err, Status::kInvalidArgument, "driving loop: needs a clock, a vehicle io and 1..%d heads",
                kMaxLoopHeads);
  for (int i = 0; i < d.head_count; ++i)
    if (d.heads[i] == nullptr) return fail(err, Status::kInvalidArgument, "driving loop: head %d is missing", i);
  if (!(p.long_range_hz > 0 && p.long_range_hz <= 100))
    return fail(err, Status::kInvalidArgument, "driving loop: long_range_hz = %g is outside (0, 100]", p.long_range_hz);
  if (p.short_period_us < 10000 || p.grab_timeout_us == 0)
    return fail(err, Status::kInvalidArgument, "driving loop: short_period_us below 10 ms or zero grab timeout");
  if (!p.ekf.has_origin)
    return fail(err, Status::kInvalidArgument, "driving loop: the pose filter needs the mission's origin");
  p_ = p;
  dev_ = d;
  gate_ = d.gate != nullptr ? d.gate : &own_gate_;
  own_gate_ = BasicSafetyGate(p.safety);
  pose::LocalTangentPlane plane;
  Status s = plane.set_origin(p.ekf.origin_lat_deg, p.ekf.origin_lon_deg, p.ekf.origin_alt_m, err);
  if (s != Status::kOk) return s;
  double up = 0;
  plane.to_enu(goal_lat_deg, goal_lon_deg, p.ekf.origin_alt_m, &goal_ltp_x_m_, &goal_ltp_y_m_, &up);
  if (!std::isfinite(goal_ltp_x_m_) || std::hypot(goal_ltp_x_m_, goal_ltp_y_m_) > 100000.0)
    return fail(err, Status::kInvalidArgument, "driving loop: goal %.7f %.7f is over 100 km from the origin",
                goal_lat_deg, goal_lon_deg);
  p_.trajectories.cell_m = p.grid.cell_m;
  if ((s = trajectories_.init(p_.trajectories, err)) != Status::kOk) return s;
  if ((s = grid_.init(p.grid, err)) != Status::kOk) return s;
  if ((s = detector_.init(d.calib, d.head_count, p.detector, err)) != Status::kOk) return s;
  if ((s = planner_.init(&trajectories_, p.planner, err)) != Status::kOk) return s;
  if (p.long_range) {
    if ((s = long_range_.init(d.calib, d.head_count, geometry, p.long_range_stage, classifier, err)) != Status::kOk)
      return s;
    for (auto& slot : slots_)
      if ((s = long_range_.cost_to_goal().allocate(&slot.result, err)) != Status::kOk) return s;
    field_.init(&slots_[0], &slots_[1], &slots_[2]);
  }
  long_range_period_us_ = static_cast<uint64_t>(std::llround(1e6 / p.long_range_hz));
  next_long_range_us_ = 0;
  long_range_head_ = 0;
  if (p.long_range && p.threaded_long_range) {
    if (p.long_range_nice < 0 || p.long_range_nice > 19)
      return fail(err, Status::kInvalidArgument, "driving loop: long_range_nice = %d is outside 0..19",
                  p.long_range_nice);
    if ((s = read_ctg_.init(geometry, p.long_range_stage.cost_to_goal, err)) != Status::kOk) return s;
    const int w = d.calib[0].width_px, h = d.calib[0].height_px;
    const size_t samples = sizeof(uint32_t) * kMaxLatencySamples;
    const size_t bytes = 2 * image_footprint_bytes(w, h, 3, 1) + samples + 2 * sizeof(float) * kMaxLatencySamples +
                         4 * kImageAlignBytes;
    if ((s = job_pool_.init(bytes, err)) != Status::kOk) return s;
    if ((s = job_pool_.alloc(w, h, 3, &job_.left, err)) != Status::kOk) return s;
    if ((s = job_pool_.alloc(w, h, 3, &job_.right, err)) != Status::kOk) return s;
    void* raw = nullptr;
    if ((s = job_pool_.alloc_raw(samples, &raw, err)) != Status::kOk) return s;
    latency_us_ = static_cast<uint32_t*>(raw);
    if ((s = job_pool_.alloc_raw(sizeof(float) * kMaxLatencySamples, &raw, err)) != Status::kOk) return s;
    worker_cpu_ms_ = static_cast<float*>(raw);
    if ((s = job_pool_.alloc_raw(sizeof(float) * kMaxLatencySamples, &raw, err)) != Status::kOk) return s;
    sort_scratch_ = static_cast<float*>(raw);
    reports_.init(&report_slots_[0], &report_slots_[1], &report_slots_[2]);
    inline_worker_ = d.schedule != nullptr && d.schedule->replays();
    if (!inline_worker_ && (s = start_worker(err)) != Status::kOk) return s;
  }
  gate_->start(d.clock->now_us());
  ready_ = true;
  return Status::kOk;
}

// The worker: created once, sleeps on the semaphore between frames.
Status DrivingLoop::start_worker(Error* err) {
  if (sem_init(&wake_, 0, 0) != 0)
    return fail(err, Status::kIoError, "driving loop: sem_init: %s", strerror(errno));
  sem_ready_ = true;
  const int rc = pthread_create(&worker_, nullptr, &DrivingLoop::worker_main, this);
  if (rc != 0) return fail(err, Status::kIoError, "driving loop: long-range worker: pthread_create: %s", strerror(rc));
  worker_started_ = true;
  return Status::kOk;
}

void* DrivingLoop::worker_main(void* self) {
  static_cast<DrivingLoop*>(self)->worker_loop();
  return nullptr;
}

void DrivingLoop::worker_loop() {
  // Below the short-range loop: a nice increment on this thread alone (Linux keeps nice per
  // thread). Not SCHED_IDLE: on a loaded machine an idle-class thread may not run for seconds,
  // and the long range still owes its rate; at nice +10 it has about a tenth of a nice-0 thread's
  // share under contention, and the loop, asleep most of its period, preempts it on waking.
  // Raising the loop instead (SCHED_FIFO, negative nice) would need CAP_SYS_NICE.
  const pid_t tid = static_cast<pid_t>(syscall(SYS_gettid));
  errno = 0;
  const int base = getpriority(PRIO_PROCESS, static_cast<id_t>(tid));
  const int want = std::min(19, base + p_.long_range_nice);
  const bool applied = errno == 0 && setpriority(PRIO_PROCESS, static_cast<id_t>(tid), want) == 0;
  worker_nice_.store(applied ? want : base, std::memory_order_relaxed);
  nice_applied_.store(applied, std::memory_order_relaxed);
  for (;;) {
    while (sem_wait(&wake_) != 0 && errno == EINTR) {
    }
    if (worker_stop_.load(std::memory_order_acquire)) break;
    run_job(true);
  }
}

void DrivingLoop::run_job(bool publish) {
  const LongRangeJob& j = job_;
  long_range_.set_cpu_clock(j.cpu_ms);
  if (j.reset) long_range_.reset(j.reset_pose);
  long_range_.set_near_points(j.near_points, j.near_count);
  PublishedField& out = field_.back();
  LongRangeReport& rep = reports_.back();
  rep = LongRangeReport();
  Error lerr;
  rep.status = long_range_.process(j.head, j.left, j.right, j.pose_local, j.goal_x_m, j.goal_y_m, j.now_us,
                                   &out.result, &rep.stats, &lerr);
  rep.ground = long_range_.ground();
  rep.handed_us = j.now_us;
  rep.epoch = j.epoch;
  rep.frame = j.frame;
  if (dev_.schedule != nullptr) rep.digest = dev_.schedule->frame_digest(long_range_);
  if (rep.status == Status::kOk) {
    out.epoch = j.epoch;
    out.frame = j.frame;
    if (publish) field_.publish();
    rep.field = true;
  } else {
    // No path (or a bad frame): the short range keeps the last field, or the straight line.
    LAGR_LOG_DEBUG("driving loop: long range: %s", lerr.message);
  }
  if (publish) {
    reports_.publish();
  } else {
    held_frame_ = j.frame;
    field_held_ = rep.field;
    report_held_ = true;
  }
  worker_busy_.store(false, std::memory_order_release);
}

// Inline: the held field and report go out in the worker's order (field first).
void DrivingLoop::publish_held(bool field, bool report) {
  if ((field || report) && field_held_) {
    field_.publish();
    field_held_ = false;
  }
  if (report && report_held_) {
    reports_.publish();
    report_held_ = false;
  }
}

void DrivingLoop::stop() {
  if (!worker_started_) return;
  worker_stop_.store(true, std::memory_order_release);
  sem_post(&wake_);
  pthread_join(worker_, nullptr);
  worker_started_ = false;
  // A frame handed but not yet begun when the stop came is dropped with the worker.
  worker_busy_.store(false, std::memory_order_relaxed);
}

// The newest of what the worker published: the ground plane always, the field when it is of the
// current epoch (frames handed before a carry solved a map that has since been cleared). The
// report is taken first and the field only with it (the worker publishes the field before the
// report), so a frame's field and ground are adopted in the same cycle: one event to record.
void DrivingLoop::take_worker_results(uint64_t now_us, CycleReport* r) {
  if (inline_worker_) {
    // What the worker had published when the live cycle took it: the held frame's field and
    // report only if the recorded adoption names them.
    uint64_t report_frame = 0, field_frame = 0;
    if (!dev_.schedule->recorded_adopted(now_us, &report_frame, &field_frame)) return;
    publish_held(field_frame == held_frame_, report_frame == held_frame_);
  }
  if (!reports_.acquire()) return;
  const bool new_field = field_.acquire();
  if (new_field && field_.front().epoch == epoch_) have_field_ = true;
  const LongRangeReport& rep = reports_.front();
  ground_ = rep.ground;
  ++results_;
  if (rep.field) ++fields_;
  const size_t k = static_cast<size_t>(samples_ % kMaxLatencySamples);
  latency_us_[k] = static_cast<uint32_t>(std::min<uint64_t>(now_us - rep.handed_us, UINT32_MAX));
  worker_cpu_ms_[k] = static_cast<float>(rep.stats.total_ms);
  ++samples_;
  if (rep.epoch == epoch_) {
    r->long_range_published = true;
    r->long_range = rep.stats;
  }
  if (dev_.schedule != nullptr)
    dev_.schedule->adopted(*this, rep.frame, new_field ? field_.front().frame : 0, rep.digest, now_us);
}

bool DrivingLoop::long_range_turn(int head, uint64_t now_us) const {
  return dev_.head_count < 2 || head == long_range_head_ || now_us >= next_long_range_us_ + long_range_period_us_ / 2;
}

// The governor: a due frame goes to the worker only if it is idle; otherwise it is skipped and
// counted, and the first pair after the worker goes idle is handed over instead.
void DrivingLoop::hand_to_worker(int head, const platform::StereoFrame& frame, uint64_t now_us, CycleReport* r) {
  if (!worker_started_ && !inline_worker_) return;  // stopped: the short range carries on alone
  const bool due = now_us >= next_long_range_us_ && long_range_turn(head, now_us);
  if (!due && !long_range_owed_) return;
  if (due) {
    while (next_long_range_us_ <= now_us) next_long_range_us_ += long_range_period_us_;
  }
  // Replay: busy unless the recorded run handed a frame now.
  const bool busy = inline_worker_ ? !dev_.schedule->recorded_handed(now_us) : worker_busy_.load(std::memory_order_acquire);
  if (busy) {
    if (due) {
      ++skipped_busy_;
      r->long_range_skipped = true;
      long_range_owed_ = true;
    }
    return;
  }
  long_range_owed_ = false;
  if (!frame.left.same_size(job_.left) || !frame.right.same_size(job_.right) || frame.left.channels != 3 ||
      frame.right.channels != 3) {
    LAGR_LOG_DEBUG("driving loop: long range: a %dx%d pair, the calibration's %dx%d", frame.left.width,
                   frame.left.height, job_.left.width, job_.left.height);
    return;
  }
  copy_image(frame.left, job_.left);
  copy_image(frame.right, job_.right);
  job_.head = head;
  job_.pose_local = r->pose_local;
  job_.goal_x_m = r->goal_x_m;
  job_.goal_y_m = r->goal_y_m;
  job_.now_us = now_us;
  job_.epoch = epoch_;
  job_.reset = reset_pending_;
  job_.reset_pose = reset_pose_;
  job_.near_count = grid_to_map_points(grid_, r->pose_local, now_us, p_.grid_to_map, job_.near_points, kMaxGridMapPoints);
  job_.cpu_ms = cpu_ms_;
  reset_pending_ = false;
  job_.frame = ++long_range_frames_;
  long_range_head_ = (head + 1) % dev_.head_count;
  r->long_range_ran = true;
  worker_busy_.store(true, std::memory_order_relaxed);
  if (dev_.schedule != nullptr) dev_.schedule->handed(job_.frame, now_us);
  if (inline_worker_) {
    // Replay: the worker was idle, so it had published the last frame's results; this one runs
    // at once on the same copy and is held until the recorded adoption.
    publish_held(true, true);
    run_job(false);
  } else {
    sem_post(&wake_);  // releases the job to the worker; never blocks
  }
}

LongRangeRunStats DrivingLoop::long_range_stats() {
  LongRangeRunStats s;
  s.frames_run = long_range_frames_;
  if (!p_.threaded_long_range || !p_.long_range) return s;
  s.skipped_busy = skipped_busy_;
  s.results = results_;
  s.fields = fields_;
  s.worker_nice = worker_nice_.load(std::memory_order_relaxed);
  s.nice_applied = nice_applied_.load(std::memory_order_relaxed);
  const int n = static_cast<int>(std::min<uint64_t>(samples_, kMaxLatencySamples));
  s.samples = n;
  if (n == 0) return s;
  for (int i = 0; i < n; ++i) sort_scratch_[i] = latency_us_[i] * 1e-3f;
  std::nth_element(sort_scratch_, sort_scratch_ + n / 2, sort_scratch_ + n);
  s.latency_median_ms = sort_scratch_[n / 2];
  s.latency_max_ms = *std::max_element(sort_scratch_, sort_scratch_ + n);
  std::copy(worker_cpu_ms_, worker_cpu_ms_ + n, sort_scratch_);
  std::nth_element(sort_scratch_, sort_scratch_ + n / 2, sort_scratch_ + n);
  s.worker_cpu_median_ms = sort_scratch_[n / 2];
  s.worker_cpu_max_ms = *std::max_element(sort_scratch_, sort_scratch_ + n);
  return s;
}

void DrivingLoop::drain_sensors(uint64_t now_us, CycleReport* r) {
  (void)r;
  batch_.clear();
  Error err;
  const Status s = dev_.io->poll(now_us, &batch_, &err);
  if (s == Status::kDeviceLost) gate_->set_perception_fault(true, err.message);
  if (batch_.has_safety) gate_->on_safety_inputs(batch_.safety);
  if (batch_.vehicle_heard) gate_->on_vehicle_heard(now_us);
  for (int i = 0; i < batch_.imu_count; ++i) {
    const msg::ImuSample& imu = batch_.imu[i];
    if (!ekf_started_ && imu.has_orientation && std::isfinite(imu.yaw_rad)) {
      pose::PoseEkfParams ep = p_.ekf;
      ep.initial_yaw_rad = imu.yaw_rad;
      ep.initial_yaw_sigma_rad = kCompassInitSigmaRad;
      Error e;
      if (ekf_.init(ep, &e) == Status::kOk) {
        ekf_started_ = true;
        odo_.reset(0, 0, imu.yaw_rad, p_.ekf.track_width_m);
        odo_started_ = true;
      } else {
        LAGR_LOG_ERROR("driving loop: pose filter: %s", e.message);
      }
    }
    if (!ekf_started_) continue;
    Error e;
    ekf_.add_imu(imu, &e);
    odo_.add_imu(imu);
    if (imu.has_orientation) {
      const double dt_s = last_imu_us_ != 0 && imu.t_us > last_imu_us_ ? (imu.t_us - last_imu_us_) * 1e-6 : 0.01;
      const double gain = dt_s / p_.compass_tau_s;
      odo_.pull_heading(imu.yaw_rad, gain > 1 ? 1 : gain);
      compass_yaw_rad_ = imu.yaw_rad;
      have_compass_ = true;
    }
    last_imu_us_ = imu.t_us;
  }
  if (!ekf_started_) return;
  for (int i = 0; i < batch_.gps_count; ++i) {
    Error e;
    ekf_.add_gps(batch_.gps[i], &e);
  }
  if (batch_.has_odometry) {
    Error e;
    ekf_.add_odometry(batch_.odometry, &e);
    odo_.add_odometry(batch_.odometry);
  }
  ekf_.predict_to(now_us);
  odo_.set_gyro_bias(ekf_.state()(pose::kGyroBias));
  // A filter whose heading left the compass (after a carry the gyro cannot know of) is given the compass's.
  const double dyaw = std::remainder(ekf_.state()(pose::kYaw) - odo_.pose().yaw_rad, 2.0 * M_PI);
  if (std::fabs(dyaw) > kFilterHeadingResetRad) {
    ekf_.set_heading(odo_.pose().yaw_rad, kCompassInitSigmaRad);
    LAGR_LOG_INFO("driving loop: pose filter heading off the compass by %.0f deg: set to the compass's", dyaw * 57.2958);
  }
}

void DrivingLoop::update_goal(CycleReport* r) {
  r->pose_filter = ekf_.pose();
  if (ekf_started_ && ekf_.has_fix()) {
    const msg::Pose2D odo = odo_.pose();
    const double ox = ekf_.state()(pose::kX) - odo.x_m;
    const double oy = ekf_.state()(pose::kY) - odo.y_m;
    const bool relocalised = ekf_.stats().relocalised != relocalised_seen_;
    relocalised_seen_ = ekf_.stats().relocalised;
    // The jump: the filter's own (its offset crept some way toward it before the filter was
    // sure), or the offset's step.
    const double jx = relocalised ? ekf_.last_jump_e_m() : ox - offset_x_m_;
    const double jy = relocalised ? ekf_.last_jump_n_m() : oy - offset_y_m_;
    if (have_offset_ && (relocalised || std::hypot(ox - offset_x_m_, oy - offset_y_m_) > p_.carry_jump_m)) {
      r->carried = true;
      r->carry_m = static_cast<float>(std::hypot(jx, jy));
    }
    // Follow slowly enough that a carry shows as a jump, fast enough to track the filter.
    if (r->carried && p_.carry_keeps_map) {
      // The robot moved by the jump in the world, so it moves by it in the odometry frame too, and
      // the offset is what it was before. Its heading is the compass's (the carry turned it; the
      // gyro was asleep).
      odo_.set_pose(odo.x_m + jx, odo.y_m + jy, have_compass_ ? compass_yaw_rad_ : odo.yaw_rad);
      offset_x_m_ = ox - jx;
      offset_y_m_ = oy - jy;
    } else if (!have_offset_ || r->carried) {
      offset_x_m_ = ox;
      offset_y_m_ = oy;
    } else {
      offset_x_m_ += 0.1 * (ox - offset_x_m_);
      offset_y_m_ += 0.1 * (oy - offset_y_m_);
    }
    have_offset_ = true;
  }
  r->pose_local = odo_.pose();
  r->goal_x_m = goal_ltp_x_m_ - offset_x_m_;
  r->goal_y_m = goal_ltp_y_m_ - offset_y_m_;
  r->goal_distance_m = std::hypot(goal_ltp_x_m_ - ekf_.state()(pose::kX), goal_ltp_y_m_ - ekf_.state()(pose::kY));
}

Status DrivingLoop::step(CycleReport* r, Error* err) {
  if (!ready_) return fail(err, Status::kInvalidArgument, "driving loop: not initialised");
  *r = CycleReport();
  const double c0 = now_ms();
  const int head = p_.alternate_heads ? next_head_ : 0;
  next_head_ = (next_head_ + 1) % dev_.head_count;
  r->head = head;
  platform::StereoFrame& frame = frame_;
  Error gerr;
  r->grab_status = dev_.heads[head]->grab(p_.grab_timeout_us, &frame, &gerr);
  const uint64_t now = dev_.clock->now_us();
  r->t_us = now;
  if (r->grab_status == Status::kOk) {
    r->frame = true;
    consecutive_timeouts_[head] = 0;
    gate_->on_stereo_pair(head, frame.t_us);
    gate_->set_camera_lost(head, false, nullptr);
  } else if (r->grab_status == Status::kDeviceLost) {
    gate_->set_camera_lost(head, true, gerr.message);
  } else if (++consecutive_timeouts_[head] >= p_.camera_timeouts_for_fault) {
    gate_->set_camera_lost(head, true, gerr.message);
  }

  drain_sensors(now, r);
  update_goal(r);
  if (r->carried) {
    LAGR_LOG_INFO("driving loop: the robot moved %.1f m without its wheels (carried): %s", r->carry_m,
                  p_.carry_keeps_map ? "moved it in the map, cleared the short-range grid"
                                     : "clearing the local maps");
    grid_.clear();
    planner_.reset();
    // A cost-to-goal solved before the carry was solved from the old place: dropped.
    if (p_.long_range && p_.threaded_long_range) {
      // The worker resets its map (if asked) before its next frame; what it solves until then is
      // dropped.
      reset_pending_ = !p_.carry_keeps_map;
      reset_pose_ = r->pose_local;
      ++epoch_;
      have_field_ = false;
    } else if (p_.long_range) {
      if (!p_.carry_keeps_map) long_range_.reset(r->pose_local);
      have_field_ = false;
      pending_valid_ = false;
    }
  }
  const bool localised = ekf_started_ && ekf_.has_fix();
  const bool threaded = p_.long_range && p_.threaded_long_range;
  if (threaded) take_worker_results(now, r);

  // Short range: the detector into the grid.
  if (r->frame && localised) {
    const double d0 = now_ms();
    const plan::GroundEstimate ground =
        threaded ? ground_ : (p_.long_range ? long_range_.ground() : plan::GroundEstimate());
    Error derr;
    if (detector_.process(head, frame.left, frame.right, r->pose_local, ground, frame.t_us, &grid_, &r->detector,
                          &derr) != Status::kOk) {
      gate_->set_perception_fault(true, derr.message);
    }
    r->detector_ms = now_ms() - d0;
  }

  // Long range: publish what has waited out its latency, then run a new frame when due (threaded:
  // hand it to the worker when it is idle).
  if (threaded) {
    if (r->frame && localised) hand_to_worker(head, frame, now, r);
  } else if (p_.long_range) {
    if (pending_valid_ && now >= pending_publish_us_) {
      field_.publish();
      pending_valid_ = false;
      r->long_range_published = true;
    }
    if (r->frame && localised && now >= next_long_range_us_ && long_range_turn(head, now)) {
      long_range_head_ = (head + 1) % dev_.head_count;
      if (pending_valid_) {  // never happens at latency = period, but a late frame must not be lost twice
        field_.publish();
        pending_valid_ = false;
      }
      Error lerr;
      const int near = grid_to_map_points(grid_, r->pose_local, now, p_.grid_to_map, near_points_, kMaxGridMapPoints);
      long_range_.set_near_points(near_points_, near);
      const Status ls = long_range_.process(head, frame.left, frame.right, r->pose_local, r->goal_x_m, r->goal_y_m,
                                            now, &field_.back().result, &r->long_range, &lerr);
      if (ls == Status::kOk) {
        pending_valid_ = true;
        pending_publish_us_ = now + long_range_period_us_;
        ++long_range_frames_;
        r->long_range_ran = true;
      } else {
        // No path (or a bad frame): keep the last published field, or the straight line.
        ++long_range_frames_;
        r->long_range_ran = true;
        LAGR_LOG_DEBUG("driving loop: long range: %s", lerr.message);
      }
      while (next_long_range_us_ <= now) next_long_range_us_ += long_range_period_us_;
    }
    if (field_.acquire()) have_field_ = true;
  }

  // Plan.
  const double p0 = now_ms();
  plan::GoalField goal;
  goal.goal_x_m = r->goal_x_m;
  goal.goal_y_m = r->goal_y_m;
  if (p_.long_range && have_field_) {
    goal.planner = threaded ? &read_ctg_ : &long_range_.cost_to_goal();
    goal.result = &field_.front().result;
    r->long_range_field = true;
  }
  r->plan = planner_.plan(r->pose_local, grid_, goal, now);
  r->planner_ms = now_ms() - p0;
  if (localised && r->goal_distance_m <= p_.goal_radius_m) at_goal_ = true;
  r->at_goal = at_goal_;
  msg::WheelCommand request = r->plan.command;
  if (!localised || at_goal_ || was_stopped_) {
    // At the goal, before the first fix, and for a cycle after every stop (so the gate sees a
    // quiet request before it lets the robot go again).
    request.left_mps = request.right_mps = 0;
    planner_.reset();
  }
  request.t_us = now;
  const float vmax = p_.trajectories.max_wheel_mps;
  request.left_mps = std::fmax(-vmax, std::fmin(vmax, request.left_mps));
  request.right_mps = std::fmax(-vmax, std::fmin(vmax, request.right_mps));
  r->sent = gate_->gate(request, now);
  r->gate_stopped = gate_->stopped();
  was_stopped_ = r->gate_stopped;
  Error serr;
  const Status ss = dev_.io->send(r->sent, &serr);
  ++cycles_;
  r->cycle_ms = now_ms() - c0;
  if (ss == Status::kDeviceLost) {
    gate_->set_perception_fault(true, serr.message);
    if (err) *err = serr;
    return ss;
  }
  return Status::kOk;
}

}  // namespace lagr::control
