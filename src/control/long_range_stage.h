// The long-range frame: stereo at full resolution -> the stereo supervisor (ground plane, five-class
// window labels) -> the labels into the polar map -> the far-field classifier (when there is one)
// -> its points into the map -> the map's traversal costs -> cost-to-goal by Dijkstra
// (plan/cost_to_goal.h). The result goes out through a CostToGoalResult the caller owns (the
// loop publishes it to the short range).
//
// Frames: the map lives in the local (odometry) frame; pose and goal come in that frame.
// Timing: cpu_ms (when set) is read around each stage for the run's per-stage figures; it is the
// app's, never read by the stage itself otherwise.
// Memory: init() allocates; process() never touches the heap. Not thread-safe (one thread owns it).
#pragma once

#include <cstdint>

#include "control/far_field.h"
#include "control/grid_to_map.h"
#include "core/camera_model.h"
#include "core/status.h"
#include "map/polar_map.h"
#include "msg/sensors.h"
#include "plan/cost_to_goal.h"
#include "plan/obstacle_detector.h"
#include "stereo/stereo_matcher.h"
#include "stereo/stereo_supervisor.h"

namespace lagr::control {

constexpr int kMaxLongRangeHeads = 2;
// The map's lethal cells stay impassable (lethal_penalty_m 0). Pricing them instead (5 m a cell
// entered) was tried on wooded-path: with unknown ground cheap, the cost then runs round whatever
// the cameras see, through what they do not, and the robot turns away from the trail it is on.
// When the map cuts the robot off the planner steers by the straight line (short_range_planner.h).
constexpr float kLethalCellPenaltyM = 0.0f;
// Under the robot (1 m) a lethal cell is dear ground, not a wall: a stray "obstacle" label there
// must not cut the robot off; the short-range grid judges what is really there. Out to 5 m, as
// before, the cost-to-goal ran through the scrub beside the trail at the unknown factor, and the
// robot followed it into the scrub.
constexpr float kGridReachM = 1.0f;
constexpr float kNearLethalCost = 254.0f;
// Walls grow by the robot's half-width (0.35 m) and a little: a gap it cannot pass closes, and the
// stereo supervisor's walls (one label per window, at the foot of what it saw: a speckled line
// along a scrub's face) become solid. Within 0.7 m ground costs at least 96 (a traversal factor
// of 4), so a route keeps to the middle of a trail instead of grazing its edge.
constexpr float kInflateM = 0.4f;
constexpr float kClearanceM = 0.7f;
constexpr float kClearanceCost = 96.0f;
// Walls grown into unseen ground only (cost_to_goal.h, "inflate_unseen_only") is not the default
// yet: measured once (seed 1, 300 s) with both heads but a classifier each, it reached cul-de-sac
// in 231.7 s / 216.1 m / 1 carry where growing over everything failed (64.2 m left, 4 carries),
// and wooded-path drove 152.8 m with 7 carries against 159.1 m with 9; not re-run since the
// heads share one classifier.
constexpr bool kInflateUnseenOnly = false;
// Past 60 m a lethal cell costs 254 instead: cells there are 10-70 m deep, their verdicts the
// classifier's, and a ring of "trees" round the goal 100 m off otherwise left the whole map
// without a route (Dijkstra settled 4-30 cells; measured on wooded-path at x = 36-44 m).
constexpr float kFarLethalFromM = 60.0f;
// The last frame's route (its first 60 m) is 15% cheaper in the next solve: at wooded-path's trail
// mouth two detours round the scrub's ends within 1% of each other took turns for 30 s, and the
// robot turned back and forth between them until the operator carried it.
constexpr float kRouteDiscount = 0.15f;
constexpr int kMaxRoutePoints = 120;  // at 0.5 m
// Unseen ground costs what the seen ground of its range costs on average (at least 36 cells, a
// fifth of a ring): far out the classifier sees mostly trunks, and with unseen ground at a fixed
// 1.5 every route swung out to where the cameras had not looked (random:4 at 120 s: 18.6 m along
// with 3 carries before, 90.5 m with none after).
constexpr int kUnknownLikeSeenCells = 36;

inline plan::CostToGoalParams far_map_cost_to_goal_params() {
  plan::CostToGoalParams p;
  p.lethal_penalty_m = kLethalCellPenaltyM;
  p.grid_reach_m = kGridReachM;
  p.near_lethal_cost = kNearLethalCost;
  p.inflate_m = kInflateM;
  p.clearance_m = kClearanceM;
  p.clearance_cost = kClearanceCost;
  p.inflate_unseen_only = kInflateUnseenOnly;
  p.far_lethal_from_m = kFarLethalFromM;
  p.route_discount = kRouteDiscount;
  p.unknown_like_seen_cells = kUnknownLikeSeenCells;
  return p;
}

struct LongRangeStageParams {
  int num_disp = 64;
  stereo::SupervisorParams supervisor;
  int window_w_px = 16;  // the supervisor's label windows over the full image
  int window_h_px = 12;
  map::PolarMapParams map;
  plan::CostToGoalParams cost_to_goal = far_map_cost_to_goal_params();
};

struct LongRangeStageStats {
  uint64_t t_us = 0;
  int head = 0;
  int stereo_valid_px = 0;
  stereo::SupervisorVerdict verdict = stereo::SupervisorVerdict::kNotProcessed;
  int labelled = 0;         // supervisor windows with a label
  int stereo_points = 0;    // of those, into the map
  int grid_points = 0;      // the short-range grid's labels into the map
  FarFieldStats far;
  int far_points_in_map = 0;
  int settled = 0;
  // CPU ms per stage (0 without a cpu_ms source).
  double stereo_ms = 0, supervisor_ms = 0, classifier_ms = 0, map_ms = 0, plan_ms = 0, total_ms = 0;
};

using CpuMsFn = double (*)();

class LongRangeStage {
 public:
  static constexpr int kMaxWindows = 4096;
  static constexpr int kMaxFarPoints = 16384;

  LongRangeStage() = default;
  LongRangeStage(const LongRangeStage&) = delete;
  LongRangeStage& operator=(const LongRangeStage&) = delete;

  // calibs: full-resolution calibrations of the heads. classifier: may be null (stereo alone).
  // @retval kOk, kInvalidArgument, kOutOfMemory (from the parts, messages name them)
  Status init(const StereoCalib* calibs, int heads, const map::PolarGeometry& geometry,
              const LongRangeStageParams& params, FarFieldClassifier* classifier, Error* err);
  void set_cpu_clock(CpuMsFn fn) { cpu_ms_ = fn; }

  // Resets the map around a pose (start, or after the robot was carried), and forgets the route.
  void reset(const msg::Pose2D& pose_local);
  // Labels for the next process() to put into the map besides the supervisor's (vehicle frame:
  // the short-range grid's view, grid_to_map.h). Not copied: the caller keeps them until then.
  void set_near_points(const map::StereoPoint* points, int count);

  // One frame of `head`. out: allocated by cost_to_goal().allocate().
  // @retval kOk; kNoData (no path to the goal: out holds what was solved, every cell unreachable);
  //         kInvalidArgument (head, image shapes)
  Status process(int head, ConstImageU8 left_rgb, ConstImageU8 right_rgb, const msg::Pose2D& pose_local,
                 double goal_x_m, double goal_y_m, uint64_t now_us, plan::CostToGoalResult* out,
                 LongRangeStageStats* stats, Error* err);

  // The ground plane of the last frame with one (vehicle frame), for the short-range detector.
  plan::GroundEstimate ground() const { return ground_; }
  const map::PolarMap& map() const { return map_; }
  const plan::CostToGoal& cost_to_goal() const { return ctg_; }
  // The supervisor of the last frame, whichever head it was (the heads take turns with one: its
  // cell grids and integral images are 4.8 MiB).
  const stereo::StereoSupervisor& supervisor() const { return supervisor_; }
  int supervisor_head() const { return supervisor_head_; }
  ConstImageU16 disparity() const { return disparity_; }
  const stereo::WindowRect* windows() const { return rects_; }
  const stereo::WindowLabel* labels() const { return labels_; }
  int window_count() const { return window_count_; }

 private:
  double now_ms() const { return cpu_ms_ ? cpu_ms_() : 0.0; }

  LongRangeStageParams p_;
  int heads_ = 0;
  int width_ = 0, height_ = 0;
  stereo::StereoMatcher matcher_;
  stereo::StereoSupervisor supervisor_;
  StereoCalib calibs_[kMaxLongRangeHeads];
  int supervisor_head_ = 0;  // whose camera supervisor_ has
  map::PolarMap map_;
  plan::CostToGoal ctg_;
  FarFieldClassifier* classifier_ = nullptr;
  ImagePool pool_;
  ImageU16 disparity_;
  uint8_t* cost_grid_ = nullptr;
  stereo::WindowRect rects_[kMaxWindows];
  stereo::WindowLabel labels_[kMaxWindows];
  int window_count_ = 0;
  map::StereoPoint stereo_points_[kMaxWindows];
  const map::StereoPoint* near_points_ = nullptr;  // the caller's, for the next process()
  int near_count_ = 0;
  map::EnergyPoint* far_points_ = nullptr;
  plan::GroundEstimate ground_;
  plan::RoutePoint route_[kMaxRoutePoints];  // the last solve's route from the robot, favoured by the next
  int route_count_ = 0;
  CpuMsFn cpu_ms_ = nullptr;
  bool ready_ = false;
};

}  // namespace lagr::control
