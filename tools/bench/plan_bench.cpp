// The long-range planning steps of every long-range frame besides vision:
//
//   grid_to_map_ms       the short-range grid's 4 m round the robot as map labels (0.1 m blocks,
//                        control/grid_to_map.h) over flat ground seen everywhere, a row of posts
//   cost_to_goal_ms      Dijkstra over the default polar map (180 bins x 79 rings) for a goal
//                        150 m off: the map seen within 40 m (ground, a wall across the way with a
//                        gap, a scatter of lethal cells beyond), unknown farther, with the driving
//                        loop's parameters (inflation, clearance, unseen ground like the seen)
#include <cmath>
#include <cstdio>
#include <vector>

#include "control/grid_to_map.h"
#include "control/long_range_stage.h"
#include "map/cost_model.h"
#include "map/polar_geometry.h"
#include "plan/cost_to_goal.h"
#include "plan/obstacle_grid.h"
#include "tools/bench/bench.h"

namespace lagr::bench {
namespace {

void bench_grid_to_map() {
  static plan::ObstacleGrid grid;
  Error err;
  if (grid.init(plan::ObstacleGridParams(), &err) != Status::kOk) {
    fprintf(stderr, "grid_to_map: %s\n", err.message);
    return;
  }
  grid.clear();
  grid.recentre(0, 0);
  for (int frame = 0; frame < 2; ++frame) {  // obstacles are confirmed by two frames
    grid.begin_frame(0, 0);
    for (double y = -4.5; y < 4.5; y += 0.05)
      for (double x = -4.5; x < 4.5; x += 0.05) grid.add_point(x, y, 0.0f);
    for (int k = 0; k < 40; ++k)
      for (float z = 0.05f; z < 0.5f; z += 0.05f) grid.add_point(-3 + 0.15 * k, 1.5, z);
    grid.commit_frame(1000000 + frame);
  }
  static map::StereoPoint points[control::kMaxGridMapPoints];
  msg::Pose2D pose;
  int n = 0;
  const Stats s = time_ms([&] {
    n = control::grid_to_map_points(grid, pose, 1000001, control::GridToMapParams(), points,
                                    control::kMaxGridMapPoints);
  });
  keep(&n);
  report("grid_to_map_ms", s);
}

void bench_cost_to_goal() {
  map::PolarGeometry g;
  Error err;
  static plan::CostToGoal ctg;
  static plan::CostToGoalResult r;
  if (map::make_polar_geometry(map::PolarGeometryParams(), &g, &err) != Status::kOk ||
      ctg.init(g, control::far_map_cost_to_goal_params(), &err) != Status::kOk || ctg.allocate(&r, &err) != Status::kOk) {
    fprintf(stderr, "cost_to_goal: %s\n", err.message);
    return;
  }
  std::vector<uint8_t> cost(ctg.cell_count(), map::kCostUnknown);
  uint32_t state = 7;
  for (int c = 0; c < ctg.cell_count(); ++c) {
    const float x = ctg.cell_dx_m(c), y = ctg.cell_dy_m(c), d = std::hypot(x, y);
    if (d > 40) continue;
    state = state * 1664525u + 1013904223u;
    const bool wall = std::fabs(x - 12) < 1 && std::fabs(y) > 2 && std::fabs(y) < 20;
    cost[c] = wall || (d > 15 && (state >> 24) < 40) ? map::kCostLethal : static_cast<uint8_t>(1 + (state >> 27));
  }
  const Stats s = time_ms([&] { ctg.solve(cost.data(), 0, 0, 150, 10, 1, &r, &err); });
  keep(&r.settled);
  report("cost_to_goal_ms", s);
}

LAGR_BENCH("grid_to_map", bench_grid_to_map);
LAGR_BENCH("cost_to_goal", bench_cost_to_goal);

}  // namespace
}  // namespace lagr::bench
