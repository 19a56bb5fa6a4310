#include "plan/short_range_planner.h"

#include <algorithm>
#include <cmath>

#include "map/cost_model.h"

namespace lagr::plan {
namespace {

constexpr float kBlockedCost = 1.0e6f;

}  // namespace

Status ShortRangePlanner::init(const TrajectorySet* set, const ShortRangePlannerParams& p, Error* err) {
  if (set == nullptr || set->count() == 0)
    return fail(err, Status::kInvalidArgument, "short-range planner: no trajectory set");
  if (!(p.lethal_height_m > 0) || !(p.soft_height_m >= 0) || !(p.soft_height_m < p.lethal_height_m))
    return fail(err, Status::kInvalidArgument,
                "short-range planner: need 0 <= soft_height_m (%g) < lethal_height_m (%g)", p.soft_height_m,
                p.lethal_height_m);
  if (!(p.stall_mark_s > 0) || !(p.stall_box_m > 0) || !(p.stall_mark_ahead_m >= 0) || !(p.stall_mark_radius_m > 0) || !(p.stall_mark_cost_m >= 0) ||
      !(p.stall_mark_memory_s > 0) || p.stall_mark_max_count < 1)
    return fail(err, Status::kInvalidArgument,
                "short-range planner: stall marks need positive time, box, radius, memory and count, cost >= 0");
  if (!(p.commit_m >= 0) || !(p.back_off_m >= 0) || !(p.late_collision_cost_m >= 0) || !(p.lookahead_m >= 0) || !(p.switch_cost_per_mps >= 0) || !(p.reverse_cost_m >= 0) || !(p.stop_cost_m >= 0) || !(p.stop_growth_m_per_s >= 0) || !(p.progress_mps >= 0))
    return fail(err, Status::kInvalidArgument, "short-range planner: negative look-ahead or cost");
  set_ = set;
  p_ = p;
  reset();
  forget_stall_marks();
  return Status::kOk;
}

void ShortRangePlanner::forget_stall_marks() {
  for (StallMark& m : marks_) m = StallMark();
}

int ShortRangePlanner::stall_mark_count() const {
  int n = 0;
  for (const StallMark& m : marks_) n += m.t_us != 0;
  return n;
}

bool ShortRangePlanner::live(const StallMark& m, uint64_t now_us) const {
  return m.t_us != 0 && now_us <= m.t_us + static_cast<uint64_t>(p_.stall_mark_memory_s * 1e6);
}

float ShortRangePlanner::stall_charge(double x, double y, uint64_t now_us) const {
  if (p_.stall_mark_cost_m <= 0) return 0;
  float charge = 0;
  for (const StallMark& m : marks_) {
    if (!live(m, now_us)) continue;
    const double d = std::hypot(x - m.x_m, y - m.y_m);
    if (d < p_.stall_mark_radius_m)
      charge += p_.stall_mark_cost_m * m.count * static_cast<float>(1.0 - d / p_.stall_mark_radius_m);
  }
  return charge;
}

// Counts again at a live mark within half the radius; else takes a free slot, else an expired
// one, else the oldest mark's.
void ShortRangePlanner::mark_stall(double x, double y, uint64_t now_us) {
  for (StallMark& m : marks_) {
    if (live(m, now_us) && std::hypot(x - m.x_m, y - m.y_m) < 0.5 * p_.stall_mark_radius_m) {
      m.count = std::min(m.count + 1, p_.stall_mark_max_count);
      m.t_us = now_us;
      return;
    }
  }
  const auto rank = [&](const StallMark& m) -> uint64_t { return m.t_us == 0 ? 0 : !live(m, now_us) ? 1 : 2 + m.t_us; };
  StallMark* slot = &marks_[0];
  for (StallMark& m : marks_)
    if (rank(m) < rank(*slot)) slot = &m;
  slot->x_m = x;
  slot->y_m = y;
  slot->t_us = now_us == 0 ? 1 : now_us;
  slot->count = 1;
}

float ShortRangePlanner::goal_cost(const GoalField& goal, double x, double y) const {
  if (goal.planner != nullptr && goal.result != nullptr) return goal.planner->cost_at(*goal.result, x, y);
  return static_cast<float>(std::hypot(goal.goal_x_m - x, goal.goal_y_m - y));
}

TrajectoryScore ShortRangePlanner::score_one(const Trajectory& t, double x, double y, double c, double s, double yaw,
                                             const ObstacleGrid& grid, const GoalField& goal,
                                             uint64_t now_us) const {
  TrajectoryScore sc;
  const bool use_map = goal.planner != nullptr && goal.result != nullptr;
  const SweptCell* cells = set_->cells(t);
  const float span = p_.lethal_height_m - p_.soft_height_m;
  for (int k = 0; k < t.cell_count; ++k) {
    // The cells the body stands on now cannot be avoided by any maneuver (and are mostly out of
    // the cameras' view): they neither block nor cost.
    if (cells[k].along_m <= 0.0f) continue;
    const double wx = x + c * cells[k].x_m - s * cells[k].y_m;
    const double wy = y + s * cells[k].x_m + c * cells[k].y_m;
    const float h = grid.height_m(wx, wy, now_us);
    if (h >= p_.lethal_height_m) {
      if (!sc.collides && !sc.late_collision) {
        sc.collision_along_m = cells[k].along_m;
        if (cells[k].along_m <= p_.commit_m) sc.collides = true;
        else sc.late_collision = true;
      }
    } else if (h > p_.soft_height_m) {
      sc.obstacle += p_.obstacle_cost_per_cell * (h - p_.soft_height_m) / span;
    }
    if (use_map) {
      const int mc = goal.planner->cell_of_point(*goal.result, wx, wy);
      if (mc >= 0) {
        const uint8_t cost = goal.result->map_cost[mc];
        if (cost == map::kCostLethal) {
          sc.map += p_.map_lethal_cost_per_cell;
        } else {
          sc.map += p_.map_cost_per_cell * (goal.planner->factor_in(*goal.result, mc) - 1.0f);
        }
      }
    }
  }
  const SweptCell* nearc = set_->near_cells(t);
  for (int k = 0; k < t.near_count; ++k) {
    const double wx = x + c * nearc[k].x_m - s * nearc[k].y_m;
    const double wy = y + s * nearc[k].x_m + c * nearc[k].y_m;
    if (grid.height_m(wx, wy, now_us) >= p_.lethal_height_m) sc.near_miss += p_.near_miss_cost_per_cell;
  }
  // The look-ahead point ahead of the end pose (or of where it must stop short of a late collision).
  float end_x = t.end_x_m, end_y = t.end_y_m, end_yaw = t.end_yaw_rad;
  if (sc.late_collision) {
    const TrajectoryPose& stop = set_->pose_at_along(t, sc.collision_along_m - p_.back_off_m);
    end_x = stop.x_m;
    end_y = stop.y_m;
    end_yaw = stop.yaw_rad;
  }
  const double ex = x + c * end_x - s * end_y;
  const double ey = y + s * end_x + c * end_y;
  sc.stall_mark = stall_charge(ex, ey, now_us);
  const double eyaw = yaw + end_yaw;
  const double lx = ex + p_.lookahead_m * std::cos(eyaw), ly = ey + p_.lookahead_m * std::sin(eyaw);
  float g = goal_cost(goal, lx, ly);
  if (g >= kUnreachable) {  // facing something lethal on the map: no credit for the heading
    const float ge = goal_cost(goal, ex, ey);
    g = ge >= kUnreachable ? kBlockedCost * 0.5f : ge + p_.lookahead_m;
  }
  sc.goal_m = g;
  sc.total = g + sc.obstacle + sc.near_miss + sc.map + sc.stall_mark;
  if (t.speed_mps < 0) sc.total += p_.reverse_cost_m;
  if (t.left_mps == 0 && t.right_mps == 0) sc.total += p_.stop_cost_m;
  if (t.speed_mps >= 0 && t.speed_mps < p_.progress_mps && stalled_since_us_ != 0 && now_us > stalled_since_us_)
    sc.total += static_cast<float>(p_.stop_growth_m_per_s * (now_us - stalled_since_us_) * 1e-6);
  if (sc.late_collision) sc.total += p_.late_collision_cost_m;
  if (sc.collides) sc.total += kBlockedCost - 1000.0f * sc.collision_along_m;
  return sc;
}

PlanResult ShortRangePlanner::plan(const msg::Pose2D& pose, const ObstacleGrid& grid, const GoalField& goal,
                                   uint64_t now_us, TrajectoryScore* scores) {
  PlanResult out;
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  float best = 0;
  int best_i = set_->stop_index();
  const Trajectory* prev = last_ >= 0 ? &set_->trajectory(last_) : nullptr;
  // Cut off on the map (every route from here crosses something it calls lethal): its field is flat
  // here and says nothing, so steer by the straight line this cycle, as without long range.
  GoalField field = goal;
  if (goal.planner != nullptr && goal.result != nullptr &&
      goal.planner->cost_at(*goal.result, pose.x_m, pose.y_m) >= kUnreachable) {
    field.planner = nullptr;
    field.result = nullptr;
    out.straight_line_fallback = true;
  }
  for (int i = 0; i < set_->count(); ++i) {
    const Trajectory& t = set_->trajectory(i);
    TrajectoryScore sc = score_one(t, pose.x_m, pose.y_m, c, s, pose.yaw_rad, grid, field, now_us);
    if (prev != nullptr) {
      sc.total += p_.switch_cost_per_mps * (std::fabs(t.left_mps - prev->left_mps) + std::fabs(t.right_mps - prev->right_mps));
    }
    if (!sc.collides) ++out.collision_free;
    if (scores != nullptr) scores[i] = sc;
    if (i == 0 || sc.total < best) {
      best = sc.total;
      best_i = i;
      out.score = sc;
    }
  }
  out.all_blocked = out.collision_free == 0;
  out.index = best_i;
  const Trajectory& t = set_->trajectory(best_i);
  out.command.t_us = now_us;
  out.command.left_mps = t.left_mps;
  out.command.right_mps = t.right_mps;
  last_ = best_i;
  if (t.speed_mps >= p_.progress_mps) {
    stalled_since_us_ = 0;
  } else if (stalled_since_us_ == 0) {
    stalled_since_us_ = now_us == 0 ? 1 : now_us;
  }
  // Going nowhere: within stall_box_m of where it was stall_mark_s ago (however it got there:
  // standing, pivoting, or in and out of a pocket), so the place in front of it is marked.
  if (anchor_us_ == 0 || std::hypot(pose.x_m - anchor_x_, pose.y_m - anchor_y_) > p_.stall_box_m) {
    anchor_x_ = pose.x_m;
    anchor_y_ = pose.y_m;
    anchor_us_ = now_us == 0 ? 1 : now_us;
    marked_us_ = 0;
  }
  const uint64_t mark_us = static_cast<uint64_t>(p_.stall_mark_s * 1e6);
  if (p_.stall_mark_cost_m > 0 && now_us >= std::max(anchor_us_, marked_us_) + mark_us) {
    mark_stall(pose.x_m + p_.stall_mark_ahead_m * c, pose.y_m + p_.stall_mark_ahead_m * s, now_us);
    marked_us_ = now_us;
  }
  return out;
}

}  // namespace lagr::plan
