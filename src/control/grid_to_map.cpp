#include "control/grid_to_map.h"

#include <algorithm>
#include <cmath>

namespace lagr::control {

int grid_to_map_points(const plan::ObstacleGrid& grid, const msg::Pose2D& pose, uint64_t now_us,
                       const GridToMapParams& p, map::StereoPoint* out, int max_points) {
  if (!(p.radius_m > 0) || !(p.block_m > 0) || max_points <= 0) return 0;
  const double cell = grid.params().cell_m;
  const int blocks = std::min(kMaxGridMapBlocks, static_cast<int>(std::ceil(p.radius_m / p.block_m)));
  const int per_block = static_cast<int>(std::ceil(p.block_m / cell));
  const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
  // The highest seen cell of block (bx, by) round the robot (kUnknown: none seen).
  auto highest = [&](int bx, int by) {
    const double x0 = pose.x_m + bx * p.block_m, y0 = pose.y_m + by * p.block_m;
    float h = plan::ObstacleGrid::kUnknown;
    for (int j = 0; j < per_block; ++j)
      for (int i = 0; i < per_block; ++i) {
        const float v = grid.height_m(x0 + (i + 0.5) * cell, y0 + (j + 0.5) * cell, now_us);
        if (v != plan::ObstacleGrid::kUnknown && v > h) h = v;
      }
    return h;
  };
  // Each block's height is read once, into a ring of three rows (by - 1, by, by + 1), each from
  // bx = -blocks - 1 to blocks: the ground test looks at the blocks beside, one further out.
  constexpr int kRow = 2 * kMaxGridMapBlocks + 2;
  float rows[3][kRow];
  auto fill = [&](int by, float* row) {
    for (int bx = -blocks - 1; bx <= blocks; ++bx) row[bx + blocks + 1] = highest(bx, by);
  };
  float* below = rows[0];
  float* here = rows[1];
  float* above = rows[2];
  fill(-blocks - 1, below);
  fill(-blocks, here);
  int n = 0;
  for (int by = -blocks; by < blocks; ++by) {
    fill(by + 1, above);
    for (int bx = -blocks; bx < blocks; ++bx) {
      // The block's centre, local frame, on a world-aligned lattice round the robot.
      const double dx = (bx + 0.5) * p.block_m, dy = (by + 0.5) * p.block_m;
      if (dx * dx + dy * dy > p.radius_m * p.radius_m) continue;
      const int k = bx + blocks + 1;
      const float h = here[k];
      if (h == plan::ObstacleGrid::kUnknown) continue;
      uint8_t label;
      if (h >= p.obstacle_height_m) {
        label = msg::kObstacle;
      } else if (h < p.ground_height_m) {
        // Not beside an obstacle: a map cell is wider than a block, and ground labels in the cell
        // of a thin wall would outvote it.
        const float t = p.obstacle_height_m;
        if (below[k - 1] >= t || below[k] >= t || below[k + 1] >= t || here[k - 1] >= t || here[k + 1] >= t ||
            above[k - 1] >= t || above[k] >= t || above[k + 1] >= t)
          continue;
        label = msg::kGround;
      } else {
        continue;
      }
      if (n == max_points) return n;
      // Into the vehicle frame.
      out[n].x_m = static_cast<float>(c * dx + s * dy);
      out[n].y_m = static_cast<float>(-s * dx + c * dy);
      out[n].label = label;
      ++n;
    }
    float* spent = below;
    below = here;
    here = above;
    above = spent;
  }
  return n;
}

}  // namespace lagr::control
