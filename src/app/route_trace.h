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

}  // namespace lagr::app
