// The short-range grid's view as map labels: a wall the grid sees comes out as obstacle labels
// where it stands (in the vehicle frame, the robot turned too), open ground as ground, what the
// grid never saw as nothing; and the map's cells there then say so.
#include "control/grid_to_map.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "map/cost_model.h"

namespace lagr::control {
namespace {

// Flat ground seen in the 3 m round (sx, sy), a wall 0.5 m high along x = wall_x (local frame).
void see_a_wall(plan::ObstacleGrid* g, double sx, double sy, double wall_x, uint64_t t_us) {
  g->clear();
  g->recentre(sx, sy);
  for (int frame = 0; frame < 2; ++frame) {  // obstacles are confirmed by two frames
    g->begin_frame(sx, sy);
    for (double y = sy - 3; y < sy + 3; y += 0.03)
      for (double x = sx - 3; x < sx + 3; x += 0.03) {
        if (std::hypot(x - sx, y - sy) > 3) continue;
        g->add_point(x, y, 0.0f);
        if (std::fabs(x - wall_x) < 0.1)
          for (float z = 0.1f; z < 0.6f; z += 0.1f) g->add_point(x, y, z);
      }
    g->commit_frame(t_us + frame);
  }
}

TEST(GridToMap, AWallSeenByTheGridIsObstacleWhereItStandsAndTheRestGround) {
  static plan::ObstacleGrid grid;
  Error err;
  ASSERT_EQ(grid.init(plan::ObstacleGridParams(), &err), Status::kOk) << err.message;
  const uint64_t t = 1000000;
  see_a_wall(&grid, 10, 20, 12, t);  // the wall 2 m east of the robot
  for (const double yaw : {0.0, M_PI / 2}) {
    msg::Pose2D pose;
    pose.x_m = 10;
    pose.y_m = 20;
    pose.yaw_rad = yaw;
    static map::StereoPoint pts[kMaxGridMapPoints];
    const int n = grid_to_map_points(grid, pose, t + 1, GridToMapParams(), pts, kMaxGridMapPoints);
    int obstacles = 0, ground = 0, misplaced = 0, beyond = 0;
    for (int i = 0; i < n; ++i) {
      // Back to the local frame.
      const double c = std::cos(yaw), s = std::sin(yaw);
      const double x = pose.x_m + c * pts[i].x_m - s * pts[i].y_m;
      const double y = pose.y_m + s * pts[i].x_m + c * pts[i].y_m;
      if (std::hypot(x - 10, y - 20) > 3.3) ++beyond;  // the grid saw nothing there
      if (pts[i].label == msg::kObstacle) {
        ++obstacles;
        if (std::fabs(x - 12) > 0.3) ++misplaced;
      } else {
        EXPECT_EQ(pts[i].label, msg::kGround);
        ++ground;
        if (std::fabs(x - 12) < 0.25) ++misplaced;  // nor beside it
      }
    }
    printf("yaw %.0f deg: %d labels, %d obstacle, %d ground\n", yaw * 180 / M_PI, n, obstacles, ground);
    // The wall, 0.2 m thick, crosses the 3 m disc over 2 * sqrt(9 - 4) = 4.5 m: about 90 blocks of
    // 0.1 m.
    EXPECT_GE(obstacles, 60);
    EXPECT_LE(obstacles, 140);
    EXPECT_GT(ground, 2000);  // the rest of the seen disc (28 m^2 is 2800 blocks)
    EXPECT_EQ(misplaced, 0);
    EXPECT_EQ(beyond, 0);
  }
}

// The grid's obstacle label is "obstacle" (map/cost_model.h): the map's cells at the wall turn
// lethal when obstacle evidence is lethal (obstacle_lethal), and dear ground (131-254) by
// default, where the short-range grid, not the map, keeps the robot out of what it saw.
TEST(GridToMap, TheMapsCellsAtTheWallTurnLethalOrDearest) {
  static plan::ObstacleGrid grid;
  Error err;
  ASSERT_EQ(grid.init(plan::ObstacleGridParams(), &err), Status::kOk) << err.message;
  const uint64_t t = 1000000;
  see_a_wall(&grid, 0, 0, 2, t);
  msg::Pose2D pose;
  static map::StereoPoint pts[kMaxGridMapPoints];
  const int n = grid_to_map_points(grid, pose, t + 1, GridToMapParams(), pts, kMaxGridMapPoints);
  map::PolarGeometry g;
  ASSERT_EQ(map::make_polar_geometry(map::PolarGeometryParams(), &g, &err), Status::kOk);
  static map::PolarMap maps[2];
  for (const bool obstacle_lethal : {true, false}) {
    SCOPED_TRACE(obstacle_lethal);
    map::PolarMap& m = maps[obstacle_lethal];
    map::PolarMapParams mp;
    mp.cost.obstacle_lethal = obstacle_lethal;
    ASSERT_EQ(m.init(g, mp, &err), Status::kOk) << err.message;
    m.reset(0, 0);
    ASSERT_EQ(m.insert_stereo(pose, t, pts, n, nullptr, &err), Status::kOk) << err.message;
    static uint8_t cost[1 << 16];
    ASSERT_LE(m.cell_count(), static_cast<int>(sizeof cost));
    m.cost_grid(t, cost);
    // The cell of every label says what the label said (away from the wall, whose cells are wider
    // than a label there).
    int wall = 0, ground = 0;
    for (int i = 0; i < n; ++i) {
      const int c = m.cell_at(pts[i].x_m, pts[i].y_m);
      ASSERT_GE(c, 0);
      if (pts[i].label == msg::kObstacle) {
        // At least half its evidence is the wall's: lethal, or (254 + 8) / 2 = 131 and dearer.
        if (obstacle_lethal) {
          EXPECT_EQ(cost[c], map::kCostLethal) << "at " << pts[i].x_m << ", " << pts[i].y_m;
        } else {
          EXPECT_GE(cost[c], 131) << "at " << pts[i].x_m << ", " << pts[i].y_m;
          EXPECT_LE(cost[c], map::kCostMaxTraversable) << "at " << pts[i].x_m << ", " << pts[i].y_m;
        }
        ++wall;
      } else {
        EXPECT_NE(cost[c], map::kCostUnknown);
        if (std::fabs(pts[i].x_m - 2) > 0.4) {  // (a cell the wall shares may be lethal or dear)
          EXPECT_NE(cost[c], map::kCostLethal) << "at " << pts[i].x_m << ", " << pts[i].y_m;
          EXPECT_LT(cost[c], 64) << "at " << pts[i].x_m << ", " << pts[i].y_m;
          ++ground;
        }
      }
    }
    EXPECT_GT(wall, 40);
    EXPECT_GT(ground, 1000);
    EXPECT_EQ(cost[m.cell_at(-6, 0)], map::kCostUnknown);  // the grid never saw it
  }
}

// The reference: every block's height read where it is needed (the ground test re-reads the
// eight beside it), in the same order.
int reference_points(const plan::ObstacleGrid& grid, const msg::Pose2D& pose, uint64_t now_us,
                     const GridToMapParams& p, std::vector<map::StereoPoint>* out) {
  const double cell = grid.params().cell_m;
  const int blocks = static_cast<int>(std::ceil(p.radius_m / p.block_m));
  const int per_block = static_cast<int>(std::ceil(p.block_m / cell));
  auto highest = [&](int bx, int by) {
    float h = plan::ObstacleGrid::kUnknown;
    for (int j = 0; j < per_block; ++j)
      for (int i = 0; i < per_block; ++i)
        h = std::max(h, grid.height_m(pose.x_m + bx * p.block_m + (i + 0.5) * cell,
                                      pose.y_m + by * p.block_m + (j + 0.5) * cell, now_us));
    return h;
  };
  for (int by = -blocks; by < blocks; ++by)
    for (int bx = -blocks; bx < blocks; ++bx) {
      const double dx = (bx + 0.5) * p.block_m, dy = (by + 0.5) * p.block_m;
      if (dx * dx + dy * dy > p.radius_m * p.radius_m) continue;
      const float h = highest(bx, by);
      if (h == plan::ObstacleGrid::kUnknown) continue;
      uint8_t label = msg::kObstacle;
      if (h < p.obstacle_height_m) {
        if (h >= p.ground_height_m) continue;
        bool beside = false;
        for (int j = -1; j <= 1; ++j)
          for (int i = -1; i <= 1; ++i) beside = beside || ((i || j) && highest(bx + i, by + j) >= p.obstacle_height_m);
        if (beside) continue;
        label = msg::kGround;
      }
      const double c = std::cos(pose.yaw_rad), s = std::sin(pose.yaw_rad);
      out->push_back({static_cast<float>(c * dx + s * dy), static_cast<float>(-s * dx + c * dy), label});
    }
  return static_cast<int>(out->size());
}

// Scattered posts of every height over patchy ground, the robot anywhere and turned any way, and
// blocks of one and of two grid cells: the same labels, in the same order, as the reference.
TEST(GridToMap, EachBlockReadOnceGivesTheReferencesLabels) {
  static plan::ObstacleGrid grid;
  Error err;
  ASSERT_EQ(grid.init(plan::ObstacleGridParams(), &err), Status::kOk) << err.message;
  static map::StereoPoint pts[kMaxGridMapPoints];
  uint32_t state = 12345;
  auto uniform = [&](double lo, double hi) {
    state = state * 1664525u + 1013904223u;
    return lo + (hi - lo) * ((state >> 8) / 16777216.0);
  };
  for (int trial = 0; trial < 6; ++trial) {
    const double sx = uniform(-20, 20), sy = uniform(-20, 20);
    double post[120][3];
    for (auto& q : post) q[0] = sx + uniform(-4.2, 4.2), q[1] = sy + uniform(-4.2, 4.2), q[2] = uniform(0.05, 0.6);
    grid.clear();
    grid.recentre(sx, sy);
    for (int frame = 0; frame < 2; ++frame) {  // obstacles are confirmed by two frames
      grid.begin_frame(sx, sy);
      for (double y = sy - 4.5; y < sy + 4.5; y += 0.05)
        for (double x = sx - 4.5; x < sx + 4.5; x += 0.05)
          if (std::fmod(std::fabs(x * 7.3 + y * 3.1), 1.0) < 0.85) grid.add_point(x, y, 0.0f);  // patchy: gaps unseen
      for (const auto& q : post)
        for (float z = 0.05f; z <= q[2]; z += 0.05f) grid.add_point(q[0], q[1], z);
      grid.commit_frame(5000000 + frame);
    }
    msg::Pose2D pose;
    pose.x_m = sx + uniform(-0.3, 0.3);
    pose.y_m = sy + uniform(-0.3, 0.3);
    pose.yaw_rad = uniform(-3.1, 3.1);
    GridToMapParams p;
    if (trial % 2) p.block_m = 0.2f;
    std::vector<map::StereoPoint> ref;
    const int want = reference_points(grid, pose, 5000001, p, &ref);
    const int got = grid_to_map_points(grid, pose, 5000001, p, pts, kMaxGridMapPoints);
    ASSERT_EQ(got, want) << "trial " << trial;
    int obstacles = 0;
    for (int i = 0; i < got; ++i) {
      ASSERT_EQ(pts[i].label, ref[i].label) << "trial " << trial << " point " << i;
      ASSERT_FLOAT_EQ(pts[i].x_m, ref[i].x_m) << "trial " << trial << " point " << i;
      ASSERT_FLOAT_EQ(pts[i].y_m, ref[i].y_m) << "trial " << trial << " point " << i;
      obstacles += pts[i].label == msg::kObstacle;
    }
    EXPECT_GT(obstacles, 8) << "trial " << trial;  // lethal only when confirmed within 3 m
    EXPECT_GT(got - obstacles, 100) << "trial " << trial;
  }
}

TEST(GridToMap, NothingWithoutARadiusAndNeverMoreThanAsked) {
  static plan::ObstacleGrid grid;
  Error err;
  ASSERT_EQ(grid.init(plan::ObstacleGridParams(), &err), Status::kOk) << err.message;
  see_a_wall(&grid, 0, 0, 1, 1000000);
  msg::Pose2D pose;
  map::StereoPoint pts[10];
  GridToMapParams off;
  off.radius_m = 0;
  EXPECT_EQ(grid_to_map_points(grid, pose, 1000001, off, pts, 10), 0);
  EXPECT_EQ(grid_to_map_points(grid, pose, 1000001, GridToMapParams(), pts, 10), 10);
}

}  // namespace
}  // namespace lagr::control
