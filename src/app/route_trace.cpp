#include "app/route_trace.h"

#include <cmath>
#include <cstdio>

namespace lagr::app {

void print_route_trace(const control::DrivingLoop& loop, const control::CycleReport& rep) {
  const plan::CostToGoalResult* f = loop.goal_field();
  if (f == nullptr) return;
  const plan::CostToGoal& ctg = loop.long_range().cost_to_goal();
  double x = rep.pose_local.x_m, y = rep.pose_local.y_m;
  float here = ctg.cost_at(*f, x, y);
  printf("route t=%.1f settled=%d cost=%.1f", rep.t_us * 1e-6, f->settled, here < plan::kUnreachable ? here : -1.0f);
  if (here >= plan::kUnreachable) {
    printf(" cut_off\n");
    return;
  }
  constexpr double kStepM = 0.5, kEveryM = 3.0, kMaxM = 120.0;
  constexpr int kDirections = 32;
  for (double walked = kStepM; walked <= kMaxM; walked += kStepM) {
    double bx = x, by = y;
    float best = here;
    for (int a = 0; a < kDirections; ++a) {
      const double th = a * 2 * M_PI / kDirections, nx = x + kStepM * std::cos(th), ny = y + kStepM * std::sin(th);
      const float c = ctg.cost_at(*f, nx, ny);
      if (c < best) best = c, bx = nx, by = ny;
    }
    if (best >= here) {
      printf(" stuck");
      break;
    }
    x = bx, y = by, here = best;
    if (std::fmod(walked + 1e-6, kEveryM) < kStepM / 2) printf(" (%.0f,%.0f:%.0f)", x, y, here);
  }
  printf("\n");
}

}  // namespace lagr::app
