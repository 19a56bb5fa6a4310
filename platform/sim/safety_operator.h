// The safety operator who walks behind the robot in a field trial, and the run's score card.
//
// An intervention is counted when the robot
//  - collides: the body has been against a solid object for contact_hold_s (long enough for the
//    controller to see its bumper), or
//  - is stuck: it has made no progress toward the goal for stuck_timeout_s. Progress is either
//    getting progress_m closer to the goal than ever before, or getting progress_m further along
//    the course's reference path than ever before (while within 5 m of it).
// The operator then carries the robot back onto the reference path, reset_back_m behind the point
// nearest the trouble (further back if that spot is blocked), facing along the path, at rest;
// never to a point nearer the goal than the robot was (a robot stuck off the course may lie
// nearest a stretch of the path far ahead: before 2026-12-22 one stuck in cul-de-sac's clearing
// was carried 100 m on along the road, to 20 m from the goal).
// Time and distance count everything driven, before and after interventions; the carry itself
// adds no distance. The goal is reached within goal_radius_m of it, or when the robot comes to
// rest within arrival_radius_m of it for arrival_rest_s: a robot that navigates by GPS stops where
// its fix says the goal is, and the fix's bias walks 1.5 m per axis (95 % of fixes within 3.7 m),
// so a judge who asked for 2 m would fail robots that did all GPS allows (three random courses
// stopped 2.0-3.3 m from the goal and were scored failed before 2026-12-22).
#pragma once

#include <cstdint>

#include "platform/sim/course.h"
#include "platform/sim/vehicle.h"

namespace lagr::sim {

struct OperatorParams {
  bool enabled = true;
  float stuck_timeout_s = 20.0f;
  float progress_m = 1.0f;
  float contact_hold_s = 1.0f;
  float reset_back_m = 4.0f;
  float goal_radius_m = 2.0f;
  float arrival_radius_m = 4.0f;
  float arrival_rest_s = 1.5f;
  float rest_mps = 0.02f;    // at rest: body speed under this...
  float rest_radps = 0.02f;  // ...and yaw rate under this
  float reference_corridor_m = 5.0f;
};

enum class InterventionKind : uint8_t { kCollision, kStuck };

struct Intervention {
  uint64_t t_us = 0;
  InterventionKind kind = InterventionKind::kStuck;
  float x_m = 0, y_m = 0;  // where the robot was
};

struct RunStats {
  uint64_t time_us = 0;        // since the start
  double distance_m = 0;       // driven over the ground
  int interventions = 0;
  int collisions = 0;          // interventions after contact
  int stuck = 0;               // interventions for no progress
  bool reached_goal = false;
  uint64_t goal_time_us = 0;   // when the goal was first reached
  static constexpr int kMaxLogged = 64;
  Intervention log[kMaxLogged];  // the first kMaxLogged interventions
};

class SafetyOperator {
 public:
  void init(const Course* course, const OperatorParams& params, const VehicleState& start, uint64_t t_us);
  // Called every physics step. Returns true when the operator steps in; then *x, *y, *yaw give
  // the pose to carry the robot to (the caller checks it for obstacles with `blocked`).
  bool watch(uint64_t t_us, const VehicleState& s, double* x, double* y, double* yaw);
  // Accumulates distance and time; call every step with the ground distance moved.
  void account(uint64_t t_us, double moved_m, const VehicleState& s);
  // Resets the progress clocks after a carry.
  void carried(uint64_t t_us, const VehicleState& s);
  // The reset pose s_m along the reference path (clamped to it).
  void reference_pose(float s_m, double* x, double* y, double* yaw) const;
  float reference_length_m() const { return reference_length_m_; }

  const RunStats& stats() const { return stats_; }

 private:
  void note_progress(uint64_t t_us, const VehicleState& s);

  const Course* course_ = nullptr;
  OperatorParams p_;
  RunStats stats_;
  uint64_t t0_us_ = 0;
  uint64_t last_progress_us_ = 0;
  uint64_t contact_since_us_ = 0;
  uint64_t rest_since_us_ = 0;
  bool in_contact_ = false;
  bool at_rest_ = false;
  float best_goal_m_ = 0;
  float best_arc_m_ = 0;
  float reference_length_m_ = 0;
};

}  // namespace lagr::sim
