// The short-range grid as stereo labels for the long-range map. The grid sees heights at 0.1 m
// from 10 Hz stereo right up to the bumper; the supervisor's window labels start metres out and
// are one per window. Without the grid's view the map's cells beside the robot are unknown, and
// the cost-to-goal routes through a bush the short range then refuses to enter: at wooded-path's
// trail mouth the field's route ran 2 m through the scrub for 25 s while the robot stood.
//
// Every block_m square within radius_m of the robot is one label: obstacle when its highest cell
// reaches obstacle_height_m (the planner's lethal height), ground when every seen cell is under
// ground_height_m (its soft height) and no block beside it is an obstacle (a map cell is wider
// than a block: ground labels sharing a thin wall's cell would outvote it), nothing otherwise or
// when unseen. Points are in the vehicle frame (x ahead, y left), as the supervisor's are. No heap;
// each block's cells are read once (three rows of blocks at a time, on the stack).
#pragma once

#include <cstdint>

#include "map/polar_map.h"
#include "msg/sensors.h"
#include "plan/obstacle_grid.h"

namespace lagr::control {

struct GridToMapParams {
  float radius_m = 4.0f;            // 0: the map gets nothing from the grid
  float block_m = 0.1f;             // the grid's cell: the map's near cells are narrower in bearing (2 deg)
  float obstacle_height_m = 0.25f;  // the short-range planner's lethal height
  float ground_height_m = 0.15f;    // ...and its soft height
};

constexpr int kMaxGridMapPoints = 6144;  // a 4 m disc of 0.1 m blocks is about 5000
constexpr int kMaxGridMapBlocks = 64;    // blocks either way from the robot: radius_m past 64 block_m is not read

// Writes up to max_points labels into out; returns how many.
int grid_to_map_points(const plan::ObstacleGrid& grid, const msg::Pose2D& pose, uint64_t now_us,
                       const GridToMapParams& params, map::StereoPoint* out, int max_points);

}  // namespace lagr::control
