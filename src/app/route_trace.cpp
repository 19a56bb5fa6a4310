#include "app/route_trace.h"

#include <cmath>
#include <cstdio>

namespace lagr::app {

void print_route_trace(const control::DrivingLoop& loop, const control::CycleReport& rep) {
  const plan::CostToGoalResult* f = loop.goal_field();
  if (f == nullptr) return;
  const plan::CostToGoal& ctg = loop.long_range().cost_to_goal();
  const double x = rep.pose_local.x_m, y = rep.pose_local.y_m;
  const float here = ctg.cost_at(*f, x, y);
  printf("route t=%.1f settled=%d cost=%.1f", rep.t_us * 1e-6, f->settled, here < plan::kUnreachable ? here : -1.0f);
  if (here >= plan::kUnreachable) {
    printf(" cut_off\n");
    return;
  }
  constexpr double kStepM = 0.5;
  constexpr int kEvery = 6, kMaxPoints = 240;  // a waypoint every 3 m, up to 120 m
  static plan::RoutePoint route[kMaxPoints];  // the loop's thread only
  bool stuck = false;
  const int n = ctg.walk_route(*f, x, y, kStepM, route, kMaxPoints, &stuck);
  for (int i = kEvery - 1; i < n; i += kEvery) printf(" (%.0f,%.0f:%.0f)", route[i].x_m, route[i].y_m, route[i].cost_m);
  if (stuck) printf(" stuck");
  printf("\n");
}

}  // namespace lagr::app
