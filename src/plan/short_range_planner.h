// The short-range planner: picks a maneuver from the dictionary (trajectory_set.h) every
// short-range cycle, scoring each by
//   collision   the first swept cell whose obstacle height (obstacle_grid.h) reaches
//               lethal_height_m: within commit_m of travel it makes the maneuver a collision,
//               chosen only when every maneuver collides (then the one that collides latest);
//               further on it is a late collision: the maneuver is scored as if it ended
//               back_off_m before it, plus late_collision_cost_m (the loop replans at 10 Hz, so
//               driving toward something it will steer round later is allowed, never through)
//   obstacles   swept cells between soft_height_m and lethal_height_m, in proportion to height
//   near misses lethal cells in the clearance band around the footprint (keeps off what it passes)
//   map         the long-range map's traversal cost under the swept cells (its near cells), when a
//               cost-to-goal is given
//   goal        the cost-to-goal at the look-ahead point: lookahead_m ahead of the end pose along
//               its heading (so heading counts: a turn in place toward a goal behind wins);
//               from the long-range planner's CostToGoal result when given, else the straight-line
//               distance to the goal (the paper's system without long-range vision), and also
//               when the map leaves the robot's own position no route (its field is flat there)
//   reverse     a fixed charge for backing up
//   stop        a charge for standing still, and a charge that grows with the time since it last
//               made progress (chose a forward speed of progress_mps or more) on every maneuver
//               slower than that: stop, turns in place, crawls. So a dead end makes it back out
//               rather than wait, pivot or creep for ever; a crawl between two stops does not
//               restart the clock, only real progress does.
//   hysteresis  switch_cost_per_mps x how far the wheel speeds move from the last choice, so equal
//               options do not make it dither
//   stall marks the places it stalled at: gone nowhere for stall_mark_s (never further than
//               stall_box_m from where it was then, however it moved: standing, pivoting, in and out
//               of a pocket), it marks the place stall_mark_ahead_m in front of it (what stops it),
//               and again every stall_mark_s it stays (each time counts, up to
//               stall_mark_max_count); a maneuver that ends within stall_mark_radius_m of a mark
//               costs stall_mark_cost_m x its count, falling linearly to nothing at the radius.
//               Why: the straight line (or a field) can lead into a pocket the short range cannot
//               see past, such as wooded-path's tall grass, where the trail bends away from the
//               goal: backing out alone leads back in, and the operator carried the robot from
//               the same spot 7 times in 300 s. The marks fill the pocket until a way round is
//               cheaper. They are in the local frame, kept stall_mark_memory_s, through stops and
//               carries (the robot carried back before the trouble meets the same trouble).
// The cells under the body at the start count for nothing: no maneuver avoids them.
// Everything in metres of cost-to-goal. Poses and the goal are in the local (odometry) frame.
// No heap; not thread-safe (one planner per loop).
#pragma once

#include <cstdint>

#include "core/status.h"
#include "msg/sensors.h"
#include "plan/cost_to_goal.h"
#include "plan/obstacle_grid.h"
#include "plan/trajectory_set.h"

namespace lagr::plan {

struct ShortRangePlannerParams {
  float lethal_height_m = 0.25f;
  float soft_height_m = 0.15f;
  float obstacle_cost_per_cell = 0.02f;   // per swept cell at the lethal height (linear from soft)
  float near_miss_cost_per_cell = 0.03f;  // per lethal cell in the clearance band
  float map_cost_per_cell = 0.004f;       // per swept cell per unit of (traversal factor - 1)
  float map_lethal_cost_per_cell = 0.05f; // per swept cell the map calls lethal
  float lookahead_m = 1.0f;
  float reverse_cost_m = 1.5f;
  float switch_cost_per_mps = 0.4f;
  float stop_cost_m = 0.5f;               // standing still must be worth it...
  float stop_growth_m_per_s = 1.0f;       // ...and no slow maneuver is, the longer it has stalled
  float progress_mps = 0.2f;              // a forward speed this high is progress (restarts the clock)
  float commit_m = 0.8f;                  // a collision within this much travel is one
  float back_off_m = 0.3f;
  float late_collision_cost_m = 1.0f;
  float stall_mark_s = 2.0f;
  float stall_box_m = 1.0f;
  float stall_mark_ahead_m = 0.6f;
  float stall_mark_radius_m = 2.0f;
  float stall_mark_cost_m = 4.0f;         // 0: no stall marks
  float stall_mark_memory_s = 120.0f;
  int stall_mark_max_count = 4;
};

// A place the robot stalled at (local frame).
struct StallMark {
  double x_m = 0, y_m = 0;
  uint64_t t_us = 0;  // last marked (0: free slot)
  int count = 0;
};
constexpr int kMaxStallMarks = 16;

// What the long-range planner publishes for the short range (null pointers: long range off).
struct GoalField {
  const CostToGoal* planner = nullptr;
  const CostToGoalResult* result = nullptr;
  double goal_x_m = 0, goal_y_m = 0;  // local frame: the straight-line fallback, and for off-map reads
};

struct TrajectoryScore {
  float total = 0;
  float goal_m = 0;
  float obstacle = 0;
  float near_miss = 0;
  float map = 0;
  float stall_mark = 0;         // the stall marks' charge at the end pose
  bool collides = false;        // within commit_m
  bool late_collision = false;  // further on
  float collision_along_m = 0;
};

struct PlanResult {
  int index = 0;                 // the chosen trajectory
  msg::WheelCommand command;     // its wheel speeds, stamped now_us
  TrajectoryScore score;
  int collision_free = 0;        // how many maneuvers were free
  bool all_blocked = false;
  bool straight_line_fallback = false;  // the map cut the robot off: steered by the straight line
};

class ShortRangePlanner {
 public:
  // `set` must outlive the planner.
  // @retval kOk, kInvalidArgument (params)
  Status init(const TrajectorySet* set, const ShortRangePlannerParams& params, Error* err);

  // Scores every maneuver from pose (local frame) and picks one. scores, when given, receives
  // set->count() entries.
  PlanResult plan(const msg::Pose2D& pose, const ObstacleGrid& grid, const GoalField& goal, uint64_t now_us,
                  TrajectoryScore* scores = nullptr);

  // Forgets the last choice (after a stop or a carry); the stall marks stay.
  void reset() {
    last_ = -1;
    stalled_since_us_ = 0;
    anchor_us_ = 0;
    marked_us_ = 0;
  }
  // Forgets the stall marks too (a new mission).
  void forget_stall_marks();
  const StallMark& stall_mark(int i) const { return marks_[i]; }
  int stall_mark_count() const;
  int last() const { return last_; }
  const ShortRangePlannerParams& params() const { return p_; }

 private:
  TrajectoryScore score_one(const Trajectory& t, double x, double y, double c, double s, double yaw,
                            const ObstacleGrid& grid, const GoalField& goal, uint64_t now_us) const;
  float goal_cost(const GoalField& goal, double x, double y) const;
  float stall_charge(double x, double y, uint64_t now_us) const;
  bool live(const StallMark& m, uint64_t now_us) const;  // marked and not yet forgotten
  void mark_stall(double x, double y, uint64_t now_us);

  const TrajectorySet* set_ = nullptr;
  ShortRangePlannerParams p_;
  int last_ = -1;
  uint64_t stalled_since_us_ = 0;  // when it stopped making progress (0: making it)
  double anchor_x_ = 0, anchor_y_ = 0;  // where it was when it last went somewhere...
  uint64_t anchor_us_ = 0;              // ...and when (0: not yet)
  uint64_t marked_us_ = 0;              // when it last left a mark there (0: not yet)
  StallMark marks_[kMaxStallMarks];
};

}  // namespace lagr::plan
