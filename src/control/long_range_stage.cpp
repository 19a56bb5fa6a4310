#include "control/long_range_stage.h"

#include <cmath>

#include "core/log.h"

namespace lagr::control {

Status LongRangeStage::init(const StereoCalib* calibs, int heads, const map::PolarGeometry& geometry,
                            const LongRangeStageParams& p, FarFieldClassifier* classifier, Error* err) {
  if (ready_) return fail(err, Status::kInvalidArgument, "long-range stage: init called twice");
  if (heads < 1 || heads > kMaxLongRangeHeads)
    return fail(err, Status::kInvalidArgument, "long-range stage: %d heads (1..%d)", heads, kMaxLongRangeHeads);
  p_ = p;
  heads_ = heads;
  width_ = calibs[0].width_px;
  height_ = calibs[0].height_px;
  Status s;
  for (int i = 0; i < heads; ++i) {
    if (calibs[i].width_px != width_ || calibs[i].height_px != height_)
      return fail(err, Status::kInvalidArgument, "long-range stage: head %d is %dx%d, head 0 %dx%d", i,
                  calibs[i].width_px, calibs[i].height_px, width_, height_);
    calibs_[i] = calibs[i];
  }
  // One supervisor for every head: each calibration is checked here, head 0's is left set.
  if ((s = supervisor_.init(calibs[0], p.supervisor, err)) != Status::kOk) return s;
  for (int i = heads - 1; i >= 0; --i)
    if ((s = supervisor_.set_camera(calibs[i], err)) != Status::kOk) return s;
  supervisor_head_ = 0;
  if ((s = matcher_.init(width_, height_, p.num_disp, stereo::StereoParams(), err)) != Status::kOk) return s;
  if ((s = map_.init(geometry, p.map, err)) != Status::kOk) return s;
  if ((s = ctg_.init(geometry, p.cost_to_goal, err)) != Status::kOk) return s;
  const size_t cells = static_cast<size_t>(map_.cell_count());
  const size_t bytes = image_footprint_bytes(width_, height_, 1, 2) + cells + sizeof(map::EnergyPoint) * kMaxFarPoints +
                       4 * kImageAlignBytes;
  if ((s = pool_.init(bytes, err)) != Status::kOk) return s;
  if ((s = pool_.alloc(width_, height_, 1, &disparity_, err)) != Status::kOk) return s;
  void* raw = nullptr;
  if ((s = pool_.alloc_raw(cells, &raw, err)) != Status::kOk) return s;
  cost_grid_ = static_cast<uint8_t*>(raw);
  if ((s = pool_.alloc_raw(sizeof(map::EnergyPoint) * kMaxFarPoints, &raw, err)) != Status::kOk) return s;
  far_points_ = static_cast<map::EnergyPoint*>(raw);
  if (p.window_w_px < 2 || p.window_h_px < 2)
    return fail(err, Status::kInvalidArgument, "long-range stage: label windows of %dx%d px", p.window_w_px,
                p.window_h_px);
  window_count_ = stereo::tile_windows(width_, height_, p.window_w_px, p.window_h_px, rects_, kMaxWindows);
  classifier_ = classifier;
  ready_ = true;
  return Status::kOk;
}

void LongRangeStage::reset(const msg::Pose2D& pose) {
  map_.reset(pose.x_m, pose.y_m);
  route_count_ = 0;
}

void LongRangeStage::set_near_points(const map::StereoPoint* points, int count) {
  near_points_ = points;
  near_count_ = points != nullptr && count > 0 ? count : 0;
}

Status LongRangeStage::process(int head, ConstImageU8 left, ConstImageU8 right, const msg::Pose2D& pose,
                               double goal_x_m, double goal_y_m, uint64_t now_us, plan::CostToGoalResult* out,
                               LongRangeStageStats* st, Error* err) {
  if (!ready_) return fail(err, Status::kInvalidArgument, "long-range stage: not initialised");
  if (head < 0 || head >= heads_) return fail(err, Status::kInvalidArgument, "long-range stage: no head %d", head);
  LongRangeStageStats local;
  LongRangeStageStats& s = st ? *st : local;
  s = LongRangeStageStats();
  s.t_us = now_us;
  s.head = head;
  const double t0 = now_ms();

  // 1. Full-resolution stereo.
  stereo::StereoStats ms;
  Error serr;
  Status rs = matcher_.compute(left, right, disparity_, &ms, &serr);
  if (rs == Status::kInvalidArgument) {
    if (err) *err = serr;
    return rs;
  }
  s.stereo_valid_px = ms.valid_px;
  const double t1 = now_ms();

  // 2. The supervisor: plane and window labels (a frame without stereo labels nothing).
  stereo::StereoSupervisor& sup = supervisor_;
  if (head != supervisor_head_) {
    if ((rs = sup.set_camera(calibs_[head], err)) != Status::kOk) return rs;
    supervisor_head_ = head;
  }
  Error sup_err;
  const Status ss = sup.process_disparity(disparity_, now_us, &sup_err);
  s.verdict = sup.frame().verdict;
  int n_stereo = 0;
  if (ss == Status::kOk) {
    const stereo::GroundPlane& g = sup.ground();
    ground_.normal = g.normal;
    ground_.offset_m = g.offset_m;
    if (sup.label_windows(rects_, window_count_, 1.0f, labels_, &sup_err) == Status::kOk) {
      for (int i = 0; i < window_count_; ++i) {
        const stereo::WindowLabel& l = labels_[i];
        if (l.label == msg::kUnlabelled || !std::isfinite(l.ground_x_m) || !std::isfinite(l.ground_y_m)) continue;
        ++s.labelled;
        stereo_points_[n_stereo++] = {l.ground_x_m, l.ground_y_m, l.label};
      }
    }
  } else {
    for (int i = 0; i < window_count_; ++i) labels_[i] = stereo::WindowLabel();
  }
  const double t2 = now_ms();

  // 3. The far field.
  int n_far = 0;
  if (classifier_ != nullptr && ss == Status::kOk) {
    Error cerr;
    if (classifier_->process(head, left, sup, now_us, far_points_, kMaxFarPoints, &n_far, &s.far, &cerr) !=
        Status::kOk) {
      LAGR_LOG_WARN("long range: %s: %s", classifier_->name(), cerr.message);
      n_far = 0;
    }
  }
  const double t3 = now_ms();

  // 4. The map.
  map::InsertStats ins;
  Error merr;
  if (n_stereo > 0 && map_.insert_stereo(pose, now_us, stereo_points_, n_stereo, &ins, &merr) == Status::kOk)
    s.stereo_points = ins.inserted;
  if (near_count_ > 0 && map_.insert_stereo(pose, now_us, near_points_, near_count_, &ins, &merr) == Status::kOk)
    s.grid_points = ins.inserted;
  near_points_ = nullptr;
  near_count_ = 0;
  if (n_far > 0 && map_.insert_energies(pose, now_us, far_points_, n_far, &ins, &merr) == Status::kOk)
    s.far_points_in_map = ins.inserted;
  map_.follow(pose);
  map_.cost_grid(now_us, cost_grid_);
  const double t4 = now_ms();

  // 5. Cost-to-goal, favouring the last route; then this one's route from the robot.
  ctg_.favour(map_.centre_x_m(), map_.centre_y_m(), route_, route_count_);
  rs = ctg_.solve(cost_grid_, map_.centre_x_m(), map_.centre_y_m(), goal_x_m, goal_y_m, now_us, out, err);
  s.settled = out->settled;
  route_count_ = rs == Status::kOk ? ctg_.walk_route(*out, pose.x_m, pose.y_m, 0.5, route_, kMaxRoutePoints, nullptr) : 0;
  const double t5 = now_ms();
  s.stereo_ms = t1 - t0;
  s.supervisor_ms = t2 - t1;
  s.classifier_ms = t3 - t2;
  s.map_ms = t4 - t3;
  s.plan_ms = t5 - t4;
  s.total_ms = t5 - t0;
  return rs;
}

}  // namespace lagr::control
