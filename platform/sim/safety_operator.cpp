#include "platform/sim/safety_operator.h"

#include <cmath>

#include "platform/sim/geometry2d.h"

namespace lagr::sim {

void SafetyOperator::init(const Course* course, const OperatorParams& params, const VehicleState& start, uint64_t t_us) {
  course_ = course;
  p_ = params;
  stats_ = RunStats();
  t0_us_ = t_us;
  const CourseShape& ref = course->reference_shape();
  reference_length_m_ = polyline_length_m(course->shape_points(ref), ref.point_count);
  best_goal_m_ = INFINITY;
  best_arc_m_ = -INFINITY;
  in_contact_ = false;
  at_rest_ = false;
  carried(t_us, start);
}

void SafetyOperator::note_progress(uint64_t t_us, const VehicleState& s) {
  const float gx = course_->goal_x_m - static_cast<float>(s.x_m), gy = course_->goal_y_m - static_cast<float>(s.y_m);
  const float goal_m = std::sqrt(gx * gx + gy * gy);
  const CourseShape& ref = course_->reference_shape();
  const PolylineHit hit = nearest_on_polyline(course_->shape_points(ref), ref.point_count, static_cast<float>(s.x_m),
                                              static_cast<float>(s.y_m));
  bool progress = false;
  if (goal_m < best_goal_m_ - p_.progress_m) {
    best_goal_m_ = goal_m;
    progress = true;
  }
  if (hit.distance_m < p_.reference_corridor_m && hit.arc_m > best_arc_m_ + p_.progress_m) {
    best_arc_m_ = hit.arc_m;
    progress = true;
  }
  if (progress) last_progress_us_ = t_us;
  if (!stats_.reached_goal && goal_m <= p_.goal_radius_m) {
    stats_.reached_goal = true;
    stats_.goal_time_us = t_us - t0_us_;
  }
  // Stopped near the goal: the time is when it came to rest.
  const bool rest = !s.contact && std::fabs(s.speed_mps) < p_.rest_mps && std::fabs(s.yaw_rate_radps) < p_.rest_radps;
  if (rest && !at_rest_) rest_since_us_ = t_us;
  at_rest_ = rest;
  if (!stats_.reached_goal && rest && goal_m <= p_.arrival_radius_m &&
      (t_us - rest_since_us_) * 1e-6f >= p_.arrival_rest_s) {
    stats_.reached_goal = true;
    stats_.goal_time_us = rest_since_us_ - t0_us_;
  }
}

void SafetyOperator::carried(uint64_t t_us, const VehicleState& s) {
  last_progress_us_ = t_us;
  in_contact_ = false;
  // Progress is measured afresh from the new spot: the best marks restart there.
  const float gx = course_->goal_x_m - static_cast<float>(s.x_m), gy = course_->goal_y_m - static_cast<float>(s.y_m);
  best_goal_m_ = std::sqrt(gx * gx + gy * gy);
  const CourseShape& ref = course_->reference_shape();
  best_arc_m_ = nearest_on_polyline(course_->shape_points(ref), ref.point_count, static_cast<float>(s.x_m),
                                    static_cast<float>(s.y_m))
                    .arc_m;
}

void SafetyOperator::account(uint64_t t_us, double moved_m, const VehicleState& s) {
  stats_.time_us = t_us - t0_us_;
  stats_.distance_m += moved_m;
  note_progress(t_us, s);
}

void SafetyOperator::reference_pose(float s_m, double* x, double* y, double* yaw) const {
  const CourseShape& ref = course_->reference_shape();
  float px, py, tx, ty;
  point_at_arc(course_->shape_points(ref), ref.point_count, s_m, &px, &py, &tx, &ty);
  *x = px;
  *y = py;
  *yaw = std::atan2(ty, tx);
}

bool SafetyOperator::watch(uint64_t t_us, const VehicleState& s, double* x, double* y, double* yaw) {
  if (!p_.enabled || stats_.reached_goal) return false;
  if (s.contact) {
    if (!in_contact_) contact_since_us_ = t_us;
    in_contact_ = true;
  } else {
    in_contact_ = false;
  }
  const bool collided = in_contact_ && (t_us - contact_since_us_) * 1e-6f >= p_.contact_hold_s;
  const bool stuck = (t_us - last_progress_us_) * 1e-6f >= p_.stuck_timeout_s;
  if (!collided && !stuck) return false;
  Intervention rec;
  rec.t_us = t_us - t0_us_;
  rec.kind = collided ? InterventionKind::kCollision : InterventionKind::kStuck;
  rec.x_m = static_cast<float>(s.x_m);
  rec.y_m = static_cast<float>(s.y_m);
  if (stats_.interventions < RunStats::kMaxLogged) stats_.log[stats_.interventions] = rec;
  ++stats_.interventions;
  if (collided) {
    ++stats_.collisions;
  } else {
    ++stats_.stuck;
  }
  const CourseShape& ref = course_->reference_shape();
  const PolylineHit hit = nearest_on_polyline(course_->shape_points(ref), ref.point_count, rec.x_m, rec.y_m);
  // Never nearer the goal than the robot was: stuck off the course (in cul-de-sac's clearing) it
  // lies nearest a stretch of the path far ahead, and the operator carries it back, not on.
  const float robot_goal_m = std::hypot(course_->goal_x_m - rec.x_m, course_->goal_y_m - rec.y_m);
  float arc = hit.arc_m;
  constexpr float kStepM = 0.5f;
  for (;;) {
    double px, py, pyaw;
    reference_pose(arc, &px, &py, &pyaw);
    if (arc <= 0 || std::hypot(course_->goal_x_m - px, course_->goal_y_m - py) >= robot_goal_m) break;
    arc = std::fmax(0.0f, arc - kStepM);
  }
  reference_pose(std::fmax(0.0f, arc - p_.reset_back_m), x, y, yaw);
  return true;
}

}  // namespace lagr::sim
