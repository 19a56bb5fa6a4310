#include "app/route_trace.h"

#include <cmath>
#include <cstdio>

#include "map/cost_model.h"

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

namespace {

char cost_char(uint8_t m) {
  if (m == map::kCostUnknown) return '.';
  if (m == map::kCostLethal) return '#';
  return static_cast<char>('0' + m / 26);
}

}  // namespace

void print_map_trace(const control::DrivingLoop& loop, const control::CycleReport& rep, TruthCellFn truth,
                     const void* ctx) {
  const plan::CostToGoalResult* f = loop.goal_field();
  if (f == nullptr) return;
  const plan::CostToGoal& ctg = loop.long_range().cost_to_goal();
  const map::PolarMap& m = loop.long_range().map();
  constexpr int kHalf = 12;  // cells of 0.5 m either side
  constexpr double kCellM = 0.5;
  const double x0 = rep.pose_local.x_m, y0 = rep.pose_local.y_m;
  for (int j = kHalf; j >= -kHalf; --j) {
    char row[3][2 * kHalf + 2];
    for (int i = -kHalf; i <= kHalf; ++i) {
      const double x = x0 + i * kCellM, y = y0 + j * kCellM;
      const int c = ctg.cell_of_point(*f, x, y), k = i + kHalf;
      const bool robot = i == 0 && j == 0;
      row[0][k] = robot ? '@' : (c < 0 ? ' ' : cost_char(m.cost(c, rep.t_us)));
      row[1][k] = robot ? '@' : (c < 0 ? ' ' : cost_char(f->map_cost[c]));
      row[2][k] = robot ? '@' : (truth ? truth(ctx, x, y) : ' ');
    }
    for (char* r : row) r[2 * kHalf + 1] = '\0';
    printf("map t=%.1f y=%+.1f  %s  %s  %s\n", rep.t_us * 1e-6, y0 + j * kCellM, row[0], row[1], row[2]);
  }
}

}  // namespace lagr::app
