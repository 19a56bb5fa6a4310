// `lagr run --trace 1`: after each long-range frame, where the cost-to-goal sends the robot. From
// the robot it walks down the field in 0.5 m steps (CostToGoal::walk_route) and prints a waypoint
// every 3 m, with the cells Dijkstra settled and the cost at the robot:
//   route t=T settled=N cost=C (x,y:c) (x,y:c) ... [stuck | cut_off]
// stuck: the walk ended where the cost stops falling short of the goal; cut_off: the robot's own
// cell has no route (the planner then steers by the straight line).
// It reads the loop's published field only; no heap.
#pragma once

#include "control/driving_loop.h"

namespace lagr::app {

void print_route_trace(const control::DrivingLoop& loop, const control::CycleReport& rep);

// `lagr run --trace 3`: the map about the robot after each long-range frame, 12.5 m square at
// 0.5 m, north up, the robot '@', three blocks side by side: the map's costs now, the planner's
// view (the published field, solved on the map one long-range frame earlier, as the short range
// steers by it: walls grown, the clearance band, lethal cells counted as dear ground near the robot
// and far out), and, when truth is given, what is really there:
//   map t=T y=Y  MAP  PLANNER  TRUTH
// A map cell is '.' unknown, '#' lethal, 0-9 its cost in 26s (1..254). truth(ctx, x, y) answers for
// a point of the loop's local frame (the simulator shifts it by its own pose error).
using TruthCellFn = char (*)(const void* ctx, double x_local_m, double y_local_m);
void print_map_trace(const control::DrivingLoop& loop, const control::CycleReport& rep, TruthCellFn truth,
                     const void* ctx);

}  // namespace lagr::app
