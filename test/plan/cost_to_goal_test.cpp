// Dijkstra over the polar map against a brute-force reference (Bellman-Ford relaxation of the
// same edges until nothing changes), on seeded random cost maps; and what the planner does on
// constructed ones: a wall makes the cost go round it, lethal cells are never crossed, the
// straight line past the map edge.
#include "plan/cost_to_goal.h"

#include <cmath>
#include <cstring>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "core/rng.h"
#include "map/cost_model.h"
#include "test/support/test_util.h"

namespace lagr::plan {
namespace {

map::PolarGeometry small_geometry() {
  map::PolarGeometryParams p;
  p.cell_res_m = 0.5;
  p.disc_radius_m = 5;  // 10 disc rings
  p.hyperbolic_rings = 6;
  p.bearing_bins = 36;
  map::PolarGeometry g;
  Error err;
  EXPECT_EQ(map::make_polar_geometry(p, &g, &err), Status::kOk) << err.message;
  return g;
}

// A solver on the default geometry (0.25 m rings out to 10 m, 79 rings, 180 bins) with its result
// allocated; map_of() gives a map of one cost with lethal cells wherever wall(x, y) of a cell's
// centre says.
struct DefaultSolver {
  CostToGoal ctg;
  CostToGoalResult r;
  explicit DefaultSolver(const CostToGoalParams& p) {
    map::PolarGeometry g;
    Error err;
    const bool ok = map::make_polar_geometry(map::PolarGeometryParams(), &g, &err) == Status::kOk &&
                    ctg.init(g, p, &err) == Status::kOk && ctg.allocate(&r, &err) == Status::kOk;
    EXPECT_TRUE(ok) << err.message;
  }
  ~DefaultSolver() { CostToGoal::release(&r); }
  template <class Wall>
  std::vector<uint8_t> map_of(uint8_t fill, Wall wall) const {
    std::vector<uint8_t> cost(ctg.cell_count(), fill);
    for (int c = 0; c < ctg.cell_count(); ++c)
      if (wall(ctg.cell_dx_m(c), ctg.cell_dy_m(c))) cost[c] = map::kCostLethal;
    return cost;
  }
  Status solve(const std::vector<uint8_t>& cost, double gx, double gy) {
    Error err;
    const Status s = ctg.solve(cost.data(), 0, 0, gx, gy, 1, &r, &err);
    EXPECT_EQ(s, Status::kOk) << err.message;
    return s;
  }
};

// The reference: every edge relaxed until a fixed point, from the same sources.
// ring_unknown (optional): each ring's factor for an unknown cell, else p.unknown_factor.
std::vector<float> brute_force(const CostToGoal& ctg, const uint8_t* cost, double cx, double cy, double gx, double gy,
                               const CostToGoalParams& p, const float* ring_unknown = nullptr) {
  const int n = ctg.cell_count();
  std::vector<double> d(n, 1e300);
  auto factor_of = [&](uint8_t c, int cell) -> double {
    if (c == map::kCostLethal) return p.lethal_penalty_m > 0 ? p.unknown_factor : 0.0f;
    if (c == map::kCostUnknown) return ring_unknown ? ring_unknown[cell / ctg.bins()] : p.unknown_factor;
    return 1.0 + c / static_cast<double>(p.cost_scale);
  };
  const int goal_cell = map::cell_of_offset(ctg.tables(), static_cast<float>(gx - cx), static_cast<float>(gy - cy));
  std::vector<uint8_t> own(cost, cost + n);
  if (goal_cell >= 0 && own[goal_cell] == map::kCostLethal) own[goal_cell] = map::kCostUnknown;
  cost = own.data();
  for (int c = 0; c < n; ++c) {
    if (factor_of(cost[c], c) <= 0) continue;
    const double dx = gx - cx - ctg.cell_dx_m(c), dy = gy - cy - ctg.cell_dy_m(c);
    if (goal_cell >= 0 && c == goal_cell) d[c] = std::hypot(dx, dy) * factor_of(cost[c], c);
    if (goal_cell < 0 && c / ctg.bins() == ctg.rings() - 1) d[c] = std::hypot(dx, dy) * p.outside_factor;
  }
  for (bool changed = true; changed;) {
    changed = false;
    for (int c = 0; c < n; ++c) {
      if (factor_of(cost[c], c) <= 0) continue;
      for (int j = 0; j < kCellNeighbours; ++j) {
        const int o = ctg.neighbours(c)[j];
        if (o < 0 || factor_of(cost[o], o) <= 0 || d[o] >= 1e300) continue;
        const double enter_o = cost[o] == map::kCostLethal ? p.lethal_penalty_m : 0.0;
        const double v = d[o] + ctg.neighbour_distance_m(c)[j] * 0.5 * (factor_of(cost[c], c) + factor_of(cost[o], o)) + enter_o;
        if (v < d[c] - 1e-9) {
          d[c] = v;
          changed = true;
        }
      }
    }
  }
  std::vector<float> out(n);
  for (int c = 0; c < n; ++c) out[c] = d[c] >= 1e300 ? kUnreachable : static_cast<float>(d[c]);
  return out;
}

void expect_dijkstra_equals_brute_force(const CostToGoalParams& p) {
  const map::PolarGeometry g = small_geometry();
  auto owned = std::make_unique<CostToGoal>();  // big (its tables): not on the stack
  CostToGoal& ctg = *owned;
  Error err;
  ASSERT_EQ(ctg.init(g, p, &err), Status::kOk) << err.message;
  CostToGoalResult r;
  ASSERT_EQ(ctg.allocate(&r, &err), Status::kOk);
  const uint64_t seed = testing::test_seed(2024);
  SCOPED_TRACE(testing::seed_trace(seed));
  Rng rng(seed);
  std::vector<uint8_t> cost(ctg.cell_count());
  for (int trial = 0; trial < 12; ++trial) {
    for (auto& c : cost) {
      const uint32_t k = rng.below(10);
      c = k == 0 ? map::kCostLethal : (k == 1 ? map::kCostUnknown : static_cast<uint8_t>(1 + rng.below(254)));
    }
    // Goals on the map and beyond its edge (~27 m here).
    const double gx = trial % 2 ? rng.uniform(-4, 4) : rng.uniform(40, 60), gy = rng.uniform(-4, 4);
    const Status s = ctg.solve(cost.data(), 0.3, -0.2, gx, gy, 1, &r, &err);
    ASSERT_TRUE(s == Status::kOk || s == Status::kNoData) << err.message;
    const std::vector<float> ref =
        brute_force(ctg, cost.data(), 0.3, -0.2, gx, gy, p, p.unknown_like_seen_cells > 0 ? r.unknown_factor : nullptr);
    int reachable = 0;
    for (int c = 0; c < ctg.cell_count(); ++c) {
      if (ref[c] >= kUnreachable) {
        EXPECT_GE(r.cost_m[c], kUnreachable) << "trial " << trial << " cell " << c;
      } else {
        ++reachable;
        EXPECT_NEAR(r.cost_m[c], ref[c], 1e-4f * (1 + ref[c])) << "trial " << trial << " cell " << c;
      }
    }
    EXPECT_GT(reachable, ctg.cell_count() / 2) << "trial " << trial;
    if (p.lethal_penalty_m > 0) {
      EXPECT_EQ(reachable, ctg.cell_count()) << "trial " << trial;
    }
  }
  CostToGoal::release(&r);
}

TEST(CostToGoal, DijkstraEqualsTheBruteForceReferenceOnRandomMaps) { expect_dijkstra_equals_brute_force(CostToGoalParams()); }

TEST(CostToGoal, DijkstraEqualsTheBruteForceReferenceWithFiniteLethalCells) {
  CostToGoalParams p;
  p.lethal_penalty_m = 5.0f;
  expect_dijkstra_equals_brute_force(p);
}

// A ring of lethal cells all round the robot (a wood's tree line seen from inside it): impassable,
// the robot's cell is cut off; with a penalty it is reachable at the price of the cells crossed,
// and an opening in the ring is still the way the cost runs.
TEST(CostToGoal, DijkstraEqualsTheBruteForceReferenceWithUnknownLikeSeen) {
  CostToGoalParams p;
  p.unknown_like_seen_cells = 20;
  expect_dijkstra_equals_brute_force(p);
}

// Unknown cells cost what the known cells of their range cost on average (lethal ones at
// far_lethal_cost), found by widening ring by ring until enough are known; never less than
// unknown_factor, and unknown_factor where not enough are known at all.
TEST(CostToGoal, UnseenGroundIsGuessedLikeTheSeenGroundOfItsRange) {
  CostToGoalParams p;
  p.unknown_like_seen_cells = 180;
  DefaultSolver s(p);
  const int bins = s.ctg.bins(), ring = 50;  // a hyperbolic ring, ~12 m out
  ASSERT_EQ(bins, 180);
  std::vector<uint8_t> cost(s.ctg.cell_count(), map::kCostUnknown);
  for (int b = 0; b < bins; ++b) cost[ring * bins + b] = b % 2 ? map::kCostLethal : 32;  // factors 8.9375, 2
  ASSERT_EQ(s.solve(cost, 100, 0), Status::kOk);
  const float mean = 0.5f * (2.0f + (1.0f + 254.0f / 32.0f));
  for (int r : {0, ring - 1, ring, ring + 1, s.ctg.rings() - 1}) EXPECT_FLOAT_EQ(s.r.unknown_factor[r], mean) << "ring " << r;
  // One known cell short of the need: every ring keeps the fixed factor.
  cost[ring * bins] = map::kCostUnknown;
  ASSERT_EQ(s.solve(cost, 100, 0), Status::kOk);
  for (int r = 0; r < s.ctg.rings(); ++r) ASSERT_FLOAT_EQ(s.r.unknown_factor[r], p.unknown_factor) << "ring " << r;
  // Ground cheaper than unknown_factor does not make unseen ground cheaper than that.
  for (int b = 0; b < bins; ++b) cost[ring * bins + b] = 1;
  ASSERT_EQ(s.solve(cost, 100, 0), Status::kOk);
  EXPECT_FLOAT_EQ(s.r.unknown_factor[ring], p.unknown_factor);
  // Off (the default), the fixed factor everywhere however much is seen.
  DefaultSolver off(CostToGoalParams{});
  for (int b = 0; b < bins; ++b) cost[ring * bins + b] = b % 2 ? map::kCostLethal : 32;
  ASSERT_EQ(off.solve(cost, 100, 0), Status::kOk);
  EXPECT_FLOAT_EQ(off.r.unknown_factor[ring], CostToGoalParams{}.unknown_factor);
}

// A trail seen as middling ground (factor 2.5) between walls that end 1 m out, unknown beyond
// them, the goal 60 m down it: with a fixed, cheap unknown the route leaves the trail for the
// ground nobody has seen; when unseen ground is guessed from what is seen there (mostly walls),
// it keeps to the trail.
TEST(CostToGoal, WithUnknownLikeSeenTheRouteKeepsToTheSeenTrail) {
  for (int with = 0; with < 2; ++with) {
    CostToGoalParams p;
    if (with) p.unknown_like_seen_cells = 30;
    DefaultSolver s(p);
    std::vector<uint8_t> cost(s.ctg.cell_count(), map::kCostUnknown);
    for (int c = 0; c < s.ctg.cell_count(); ++c) {
      const float x = s.ctg.cell_dx_m(c), y = std::fabs(s.ctg.cell_dy_m(c));
      if (x > -1.0f && x < 65.0f && y < 1.5f) cost[c] = 48;
      else if (x > 4.0f && x < 65.0f && y < 2.5f) cost[c] = map::kCostLethal;
    }
    ASSERT_EQ(s.solve(cost, 60, 0), Status::kOk);
    RoutePoint route[256];
    bool stuck = true;
    const int n = s.ctg.walk_route(s.r, 0, 0, 0.5, route, 256, &stuck);
    ASSERT_GT(n, 20);
    EXPECT_FALSE(stuck);
    float widest = 0;
    for (int i = 0; i < n; ++i) widest = std::max(widest, std::fabs(route[i].y_m));
    if (with) {
      EXPECT_LT(widest, 1.5f) << "left the trail";
      EXPECT_GT(s.r.unknown_factor[60], 2.5f);
    } else {
      EXPECT_GT(widest, 2.5f) << "kept to the trail with unseen ground cheaper";
    }
  }
}

TEST(CostToGoal, AClosedRingOfLethalCellsCostsItsPenaltyInsteadOfCuttingTheRobotOff) {
  map::PolarGeometry g;
  Error err;
  ASSERT_EQ(map::make_polar_geometry(map::PolarGeometryParams(), &g, &err), Status::kOk);
  CostToGoalParams walled, priced;
  priced.lethal_penalty_m = 5.0f;
  static CostToGoal a, b;
  ASSERT_EQ(a.init(g, walled, &err), Status::kOk) << err.message;
  ASSERT_EQ(b.init(g, priced, &err), Status::kOk) << err.message;
  CostToGoalResult ra, rb;
  ASSERT_EQ(a.allocate(&ra, &err), Status::kOk);
  ASSERT_EQ(b.allocate(&rb, &err), Status::kOk);
  std::vector<uint8_t> cost(a.cell_count(), 1);
  for (int c = 0; c < a.cell_count(); ++c) {
    const float r = std::hypot(a.cell_dx_m(c), a.cell_dy_m(c));
    if (r > 6.0f && r < 7.0f) cost[c] = map::kCostLethal;  // 1 m thick: 4 rings of 0.25 m
  }
  ASSERT_EQ(a.solve(cost.data(), 0, 0, 20, 0, 1, &ra, &err), Status::kOk) << err.message;
  ASSERT_EQ(b.solve(cost.data(), 0, 0, 20, 0, 1, &rb, &err), Status::kOk) << err.message;
  EXPECT_GE(a.cost_at(ra, 0, 0), kUnreachable);
  const float f = b.factor(1), fu = priced.unknown_factor;
  const float through = b.cost_at(rb, 0, 0);
  // 19 m of open ground, 1 m of ring at the unknown factor and 4 cells entered at 5 m each.
  EXPECT_GT(through, 19.0f * f + fu + 20.0f - 1.0f);
  EXPECT_LT(through, 19.0f * f + fu + 20.0f + 1.5f);
  // Across the robot the gradient still points at the goal.
  EXPECT_LT(b.cost_at(rb, 1.0, 0), b.cost_at(rb, -1.0, 0));
  // An opening beside the robot draws the cost round: toward it is now downhill.
  for (int c = 0; c < a.cell_count(); ++c) {
    const float x = a.cell_dx_m(c), y = a.cell_dy_m(c);
    if (cost[c] == map::kCostLethal && y > 0 && std::fabs(x) < 1.0f) cost[c] = 1;
  }
  ASSERT_EQ(b.solve(cost.data(), 0, 0, 20, 0, 1, &rb, &err), Status::kOk) << err.message;
  EXPECT_LT(b.cost_at(rb, 0, 1.0), b.cost_at(rb, 0, -1.0));
  EXPECT_LT(b.cost_at(rb, 0, 0), through - 5.0f);
  CostToGoal::release(&ra);
  CostToGoal::release(&rb);
}

// Within grid_reach_m the short-range grid judges obstacles: a lethal wall there is unknown ground
// to the long-range planner (and in the map copy the result keeps), one further out is not.
TEST(CostToGoal, LethalCellsWithinTheGridsReachCountAsUnknown) {
  map::PolarGeometry g;
  Error err;
  ASSERT_EQ(map::make_polar_geometry(map::PolarGeometryParams(), &g, &err), Status::kOk);
  CostToGoalParams p;
  p.grid_reach_m = 5.0f;
  static CostToGoal ctg;
  ASSERT_EQ(ctg.init(g, p, &err), Status::kOk) << err.message;
  CostToGoalResult r;
  ASSERT_EQ(ctg.allocate(&r, &err), Status::kOk);
  std::vector<uint8_t> cost(ctg.cell_count(), 1);
  int near_wall = -1, far_wall = -1;
  for (int c = 0; c < ctg.cell_count(); ++c) {
    const float x = ctg.cell_dx_m(c), y = ctg.cell_dy_m(c);
    if (std::fabs(y) < 6.0f && (std::fabs(x - 3.0f) < 0.3f || std::fabs(x - 8.0f) < 0.3f)) {
      cost[c] = map::kCostLethal;
      if (std::fabs(y) < 0.2f) (x < 5 ? near_wall : far_wall) = c;
    }
  }
  ASSERT_GE(near_wall, 0);
  ASSERT_GE(far_wall, 0);
  ASSERT_EQ(ctg.solve(cost.data(), 0, 0, 12, 0, 1, &r, &err), Status::kOk) << err.message;
  EXPECT_EQ(r.map_cost[near_wall], map::kCostUnknown);
  EXPECT_EQ(r.map_cost[far_wall], map::kCostLethal);
  EXPECT_LT(ctg.cost_at(r, 3.0, 0.0), kUnreachable);   // inside the reach: crossed
  EXPECT_GE(ctg.cost_at(r, 8.0, 0.0), kUnreachable);   // beyond it: a wall (penalty 0)
  // The far wall still sends the cost round its end: the robot's cost is the detour's.
  EXPECT_GT(ctg.cost_at(r, 0.0, 0.0), 2 * std::hypot(6.0f, 6.0f) * ctg.factor(1) - 1.0f);
  CostToGoal::release(&r);
}

TEST(CostToGoal, ANegativeLethalPenaltyIsRefused) {
  map::PolarGeometry g;
  Error err;
  ASSERT_EQ(map::make_polar_geometry(map::PolarGeometryParams(), &g, &err), Status::kOk);
  CostToGoalParams p;
  p.lethal_penalty_m = -1.0f;
  static CostToGoal ctg;
  EXPECT_EQ(ctg.init(g, p, &err), Status::kInvalidArgument);
  EXPECT_NE(std::strstr(err.message, "lethal_penalty_m"), nullptr) << err.message;
}

TEST(CostToGoal, AWallMakesTheCostGoRoundItAndLethalCellsAreNeverCrossed) {
  static CostToGoal ctg;
  Error err;
  map::PolarGeometry g;
  ASSERT_EQ(map::make_polar_geometry(map::PolarGeometryParams(), &g, &err), Status::kOk);
  ASSERT_EQ(ctg.init(g, CostToGoalParams(), &err), Status::kOk) << err.message;
  CostToGoalResult r;
  ASSERT_EQ(ctg.allocate(&r, &err), Status::kOk);
  std::vector<uint8_t> cost(ctg.cell_count(), 1);  // all seen, super-ground
  // A wall across x = 5 from y = -4 to y = 4, lethal.
  for (int c = 0; c < ctg.cell_count(); ++c) {
    const float x = ctg.cell_dx_m(c), y = ctg.cell_dy_m(c);
    if (std::fabs(x - 5.0f) < 0.3f && std::fabs(y) < 4.0f) cost[c] = map::kCostLethal;
  }
  ASSERT_EQ(ctg.solve(cost.data(), 0, 0, 8, 0, 1, &r, &err), Status::kOk) << err.message;
  const float f = ctg.factor(1);
  // Behind the wall, the straight line is 8 m; round the end of the wall it is at least
  // hypot(5, 4) + hypot(3, 4) = 11.4 m.
  const float at_robot = ctg.cost_at(r, 0, 0);
  EXPECT_GT(at_robot, 11.4f * f - 0.2f);
  EXPECT_LT(at_robot, 11.4f * f * 1.1f);
  EXPECT_GE(ctg.cost_at(r, 5.0, 0.0), kUnreachable);  // in the wall
  // Near the goal it is the straight distance, give or take a cell's size at either end (the graph
  // runs through cell centres, up to 0.13 m off the line here).
  EXPECT_NEAR(ctg.cost_at(r, 7.0, 0.0), 1.0f * f, 0.4f) << "goal cell " << ctg.cell_of_point(r, 8, 0) << " here "
                                                         << ctg.cell_of_point(r, 7, 0);
  // Going round: a point beside the wall's end is cheaper than one the same distance straight behind.
  EXPECT_LT(ctg.cost_at(r, 3.0, 4.5), ctg.cost_at(r, 3.0, 0.0));
  CostToGoal::release(&r);
}

TEST(CostToGoal, PastTheMapEdgeTheGoalIsAStraightLine) {
  static CostToGoal ctg;
  Error err;
  map::PolarGeometry g;
  ASSERT_EQ(map::make_polar_geometry(map::PolarGeometryParams(), &g, &err), Status::kOk);
  ASSERT_EQ(ctg.init(g, CostToGoalParams(), &err), Status::kOk);
  CostToGoalResult r;
  ASSERT_EQ(ctg.allocate(&r, &err), Status::kOk);
  std::vector<uint8_t> cost(ctg.cell_count(), map::kCostUnknown);
  ASSERT_EQ(ctg.solve(cost.data(), 10, 20, 510, 20, 1, &r, &err), Status::kOk);
  EXPECT_FALSE(r.goal_on_map);
  // Across unknown terrain (factor 1.5) to the edge at 205 m, then 295 m of straight line.
  const float c = ctg.cost_at(r, 10, 20);
  EXPECT_GT(c, 205 * 1.5f + 295 - 40);
  EXPECT_LT(c, 205 * 1.5f + 295 + 40);
  // Moving toward the goal always pays.
  EXPECT_LT(ctg.cost_at(r, 12, 20), ctg.cost_at(r, 10, 20));
  EXPECT_LT(ctg.cost_at(r, 10, 20), ctg.cost_at(r, 8, 20));
  CostToGoal::release(&r);
}

// With near_lethal_cost set, a wall within the grid's reach is dear ground instead of free
// (unknown): the short range still judges it, but the cost-to-goal no longer runs through it.
TEST(CostToGoal, ANearWallCanBeMadeDearInsteadOfUnknown) {
  CostToGoalParams p;
  p.grid_reach_m = 5.0f;
  p.near_lethal_cost = 254.0f;
  DefaultSolver s(p);
  const std::vector<uint8_t> cost =
      s.map_of(1, [](float x, float y) { return std::fabs(y) < 2.0f && std::fabs(x - 3.0f) < 0.3f; });
  ASSERT_EQ(s.solve(cost, 12, 0), Status::kOk);
  EXPECT_EQ(s.r.map_cost[s.ctg.cell_of_point(s.r, 3.0, 0.0)], 254);
  // Passable, but the route goes round the 4 m wall's end rather than through its 0.6 m at a
  // factor of ~9: the robot's cost is at least the detour's, and the wall's cells cost more than
  // ground beside the wall's end.
  EXPECT_LT(s.ctg.cost_at(s.r, 3.0, 0.0), kUnreachable);
  EXPECT_GT(s.ctg.cost_at(s.r, 0.0, 0.0), std::hypot(3.0f, 2.0f) + std::hypot(9.0f, 2.0f) - 0.5f);
  EXPECT_GT(s.ctg.cost_at(s.r, 3.0, 0.0), s.ctg.cost_at(s.r, 3.0, 2.6));
}

// The clearance: every traversable or unknown cell whose centre lies within inflate_m of a lethal
// cell's centre becomes lethal (the robot's half-width: a gap it cannot pass closes), and within
// clearance_m costs at least clearance_cost; nothing else changes. Checked against a brute-force
// search over every pair of cells, on a map of random walls.
// With inflate_unseen_only only unknown cells grow lethal; seen ones get the clearance cost.
void expect_inflation_equals_brute_force(bool unseen_only) {
  CostToGoalParams p;
  p.inflate_unseen_only = unseen_only;
  p.inflate_m = 0.3f;
  p.clearance_m = 0.6f;
  p.clearance_cost = 96.0f;
  DefaultSolver s(p);
  const int n = s.ctg.cell_count();
  std::vector<uint8_t> cost(n, 0);
  Rng rng(7);
  for (int c = 0; c < n; ++c) {
    const uint32_t u = rng.next_u32() % 100;
    cost[c] = u < 3 ? map::kCostLethal : (u < 50 ? map::kCostUnknown : static_cast<uint8_t>(1 + u % 150));
  }
  ASSERT_EQ(s.solve(cost, 40, 0), Status::kOk);
  const int goal_cell = s.ctg.cell_of_point(s.r, 40, 0);
  int inflated = 0, raised = 0, checked = 0;
  for (int c = 0; c < n; ++c) {
    const float cx = s.ctg.cell_dx_m(c), cy = s.ctg.cell_dy_m(c);
    if (std::hypot(cx, cy) > 40.0f || c == goal_cell) continue;
    float nearest2 = 1e30f;
    for (int o = 0; o < n; ++o) {
      if (cost[o] != map::kCostLethal) continue;
      const float dx = s.ctg.cell_dx_m(o) - cx, dy = s.ctg.cell_dy_m(o) - cy;
      nearest2 = std::min(nearest2, dx * dx + dy * dy);
    }
    uint8_t want = cost[c];
    const bool grows = !unseen_only || cost[c] == map::kCostUnknown;
    if (cost[c] != map::kCostLethal && grows && nearest2 <= p.inflate_m * p.inflate_m) want = map::kCostLethal;
    else if (cost[c] != map::kCostLethal && nearest2 <= p.clearance_m * p.clearance_m && cost[c] < 96) want = 96;
    ASSERT_EQ(s.r.map_cost[c], want) << "cell " << c << " at (" << cx << ", " << cy << ") map cost " << int(cost[c]);
    inflated += want == map::kCostLethal && cost[c] != map::kCostLethal;
    raised += want == 96 && cost[c] != 96;
    ++checked;
  }
  EXPECT_GT(inflated, 100);
  EXPECT_GT(raised, 100);
  EXPECT_GT(checked, 10000);
}

TEST(CostToGoal, CellsNearAWallAreInflatedAndCostAtLeastTheClearanceCost) { expect_inflation_equals_brute_force(false); }
TEST(CostToGoal, WallsGrowIntoUnseenGroundOnlyWhenAsked) { expect_inflation_equals_brute_force(true); }

// A trail of seen ground between speckled walls (lethal cells every 0.5 m, unseen between), and
// stray lethal cells across it, as the supervisor leaves them. Grown over everything, the strays
// close the trail and the route goes round; grown into unseen ground only, the trail stays open
// between them, and the speckled walls' gaps still close.
TEST(CostToGoal, StrayWallCellsOnSeenGroundDoNotCloseATrailWhenWallsGrowIntoUnseenOnly) {
  for (const bool unseen_only : {false, true}) {
    CostToGoalParams p;
    p.inflate_m = 0.4f;
    p.clearance_m = 0.7f;
    p.clearance_cost = 96.0f;
    p.inflate_unseen_only = unseen_only;
    DefaultSolver s(p);
    std::vector<uint8_t> cost(s.ctg.cell_count(), map::kCostUnknown);
    for (int c = 0; c < s.ctg.cell_count(); ++c) {
      const float x = s.ctg.cell_dx_m(c), y = s.ctg.cell_dy_m(c);
      if (x < 1.0f || x > 9.0f) {
        cost[c] = 8;  // open ground before and after
      } else if (std::fabs(y) < 0.9f) {
        cost[c] = 8;  // the trail
      } else if (std::fabs(y) < 1.6f) {
        cost[c] = 8;  // its margins, seen
      } else if (std::fabs(y) < 2.0f && std::fmod(x, 0.5f) < 0.25f) {
        cost[c] = map::kCostLethal;  // speckled scrub faces, unseen between
      } else if (std::fabs(y) >= 2.0f && std::fabs(y) < 6.0f) {
        cost[c] = map::kCostLethal;  // the scrub behind
      }
    }
    // Stray cells across the trail every 0.6 m (a shadow's edge read as a foot): grown by 0.4 m
    // they leave no way past.
    for (const double y : {-1.2, -0.6, 0.0, 0.6, 1.2}) cost[s.ctg.cell_of_point(s.r, 5.0, y)] = map::kCostLethal;
    ASSERT_EQ(s.solve(cost, 12.0, 0), Status::kOk);
    const float robot = s.ctg.cost_at(s.r, 0.0, 0.0);
    ASSERT_LT(robot, kUnreachable);
    // Down the trail: 12 m at factor 1 + 8/cost_scale, and a few metres of clearance.
    const float straight = 12.0f * s.ctg.factor(8);
    if (unseen_only) {
      EXPECT_LT(robot, straight + 8.0f) << "down the trail past the stray cell";
      // The speckled faces are walls: no cell between them is cheaper than the clearance.
      for (float x = 1.5f; x < 8.5f; x += 0.1f) {
        const int c = s.ctg.cell_of_point(s.r, x, 1.8);
        EXPECT_TRUE(s.r.map_cost[c] == map::kCostLethal) << "a gap in the face at x = " << x;
      }
    } else {
      EXPECT_GT(robot, straight + 8.0f) << "the trail is closed: round the scrub";
    }
  }
}

// A wall with a gap narrower than the robot: inflated, the gap closes and the cost goes round the
// wall's end; a gap wider than twice the inflation stays open.
TEST(CostToGoal, InflationClosesAGapTooNarrowToPassAndLeavesAWideOneOpen) {
  for (const float gap : {0.5f, 1.6f}) {
    CostToGoalParams p;
    p.inflate_m = 0.4f;
    p.clearance_m = 0.4f;
    p.clearance_cost = 1.0f;
    DefaultSolver s(p);
    const std::vector<uint8_t> cost = s.map_of(1, [gap](float x, float y) {
      return std::fabs(x - 6.0f) < 0.2f && std::fabs(y) < 4.0f && std::fabs(y) > gap / 2;
    });
    ASSERT_EQ(s.solve(cost, 9.0, 0), Status::kOk);
    const float robot = s.ctg.cost_at(s.r, 0.0, 0.0);
    if (gap < 0.8f) {
      EXPECT_GE(s.ctg.cost_at(s.r, 6.0, 0.0), kUnreachable) << "the narrow gap is closed";
      EXPECT_GT(robot, std::hypot(6.0f, 4.0f) + std::hypot(3.0f, 4.0f) - 0.5f) << "round the wall's end";
    } else {
      EXPECT_LT(s.ctg.cost_at(s.r, 6.0, 0.0), kUnreachable) << "the wide gap is open";
      EXPECT_LT(robot, 9.0f * s.ctg.factor(1) + 0.5f) << "straight through it";
    }
  }
}

// Far cells are tens of metres deep and their lethal verdicts are the classifier's guesses: a ring
// of them round a far goal must not cut the whole map off from it. Beyond far_lethal_from_m they
// cost far_lethal_cost instead.
TEST(CostToGoal, LethalGuessesRoundAFarGoalDoNotCutTheMapOff) {
  for (int with = 0; with < 2; ++with) {
    CostToGoalParams p;
    if (with) p.far_lethal_from_m = 60.0f;
    DefaultSolver s(p);
    // The trees on the horizon, the goal among them.
    const std::vector<uint8_t> cost = s.map_of(0, [](float x, float y) { return std::hypot(x, y) > 90.0f; });
    ASSERT_EQ(s.solve(cost, 120, 0), Status::kOk);
    if (with) {
      EXPECT_LT(s.ctg.cost_at(s.r, 0.0, 0.0), kUnreachable);
      EXPECT_GT(s.r.settled, s.ctg.cell_count() / 2);
      // Cheaper straight toward the goal than away from it.
      EXPECT_LT(s.ctg.cost_at(s.r, 2.0, 0.0), s.ctg.cost_at(s.r, -2.0, 0.0));
    } else {
      EXPECT_GE(s.ctg.cost_at(s.r, 0.0, 0.0), kUnreachable);
      EXPECT_LT(s.r.settled, 10);
    }
  }
}

// In a corridor 2.4 m wide the cost-to-goal is least on its centre line, not along either wall.
TEST(CostToGoal, WithAClearanceTheCheapestWayDownACorridorIsItsMiddle) {
  for (int with = 0; with < 2; ++with) {
    CostToGoalParams p;
    if (with) p.clearance_m = 0.6f, p.clearance_cost = 96.0f;
    DefaultSolver s(p);
    const std::vector<uint8_t> cost = s.map_of(1, [](float x, float y) {
      return x > 1.0f && x < 9.5f && std::fabs(y) > 1.2f && std::fabs(y) < 3.0f;
    });
    ASSERT_EQ(s.solve(cost, 9.0, 0), Status::kOk);
    const float middle = s.ctg.cost_at(s.r, 5.0, 0.0), by_wall = s.ctg.cost_at(s.r, 5.0, 1.0);
    if (with) {
      EXPECT_GT(by_wall, middle + 0.5f) << "middle " << middle << " by the wall " << by_wall;
    } else {
      EXPECT_LT(by_wall, middle + 0.5f) << "middle " << middle << " by the wall " << by_wall;
    }
  }
}

// The route's side of a wall across x = 5: the y where it crosses x = 5 (0 if it never does).
float side_at_the_wall(const RoutePoint* route, int n) {
  for (int i = 0; i < n; ++i)
    if (route[i].x_m >= 5.0f) return route[i].y_m;
  return 0;
}

// A wall across x = 5 from y = y_from to y_to, the goal at (10, 0): the route from the robot.
int route_round(DefaultSolver* s, float y_from, float y_to, RoutePoint* route, int max_points) {
  const std::vector<uint8_t> cost = s->map_of(1, [&](float x, float y) {
    return std::fabs(x - 5.0f) < 0.3f && y > y_from && y < y_to;
  });
  s->solve(cost, 10, 0);
  bool stuck = true;
  const int n = s->ctg.walk_route(s->r, 0, 0, 0.5, route, max_points, &stuck);
  EXPECT_FALSE(stuck);
  EXPECT_GT(n, 0);
  if (n > 0) {
    EXPECT_LT(std::hypot(route[n - 1].x_m - 10.0f, route[n - 1].y_m), 0.6f);  // it ends at the goal
  }
  for (int i = 1; i < n; ++i) EXPECT_LT(route[i].cost_m, route[i - 1].cost_m);  // downhill all the way
  return n;
}

TEST(CostToGoal, TheLastRouteStandsUntilAnotherIsClearlyCheaper) {
  CostToGoalParams p;
  p.route_discount = 0.15f;
  DefaultSolver s(p);
  RoutePoint north[256], route[256];
  // The wall's south end 0.5 m nearer the line: south is the cheaper way, by about 3%.
  const int n_south = route_round(&s, -3.5f, 4.0f, route, 256);
  EXPECT_LT(side_at_the_wall(route, n_south), -3.0f);
  // Had the robot been going north (the same wall's mirror image), it keeps going north...
  const int n_north = route_round(&s, -4.0f, 3.5f, north, 256);
  EXPECT_GT(side_at_the_wall(north, n_north), 3.0f);
  s.ctg.favour(0, 0, north, n_north);
  int n = route_round(&s, -3.5f, 4.0f, route, 256);
  EXPECT_GT(side_at_the_wall(route, n), 3.0f) << "a 3% cheaper way took the robot off its route";
  // ...for one solve only: the marks are spent.
  n = route_round(&s, -3.5f, 4.0f, route, 256);
  EXPECT_LT(side_at_the_wall(route, n), -3.0f);
  // A way much cheaper (north round a wall 6 m long, south round 1.5 m) wins over the favoured one.
  s.ctg.favour(0, 0, north, n_north);
  n = route_round(&s, -1.5f, 6.0f, route, 256);
  EXPECT_LT(side_at_the_wall(route, n), -1.0f);
  // Without a discount the favour changes nothing.
  DefaultSolver plain(CostToGoalParams{});
  plain.ctg.favour(0, 0, north, n_north);
  n = route_round(&plain, -3.5f, 4.0f, route, 256);
  EXPECT_LT(side_at_the_wall(route, n), -3.0f);
}

TEST(CostToGoal, ClearanceAndNearWallCostsOutOfRangeAreRefused) {
  map::PolarGeometry g;
  Error err;
  ASSERT_EQ(map::make_polar_geometry(map::PolarGeometryParams(), &g, &err), Status::kOk);
  static CostToGoal ctg;
  CostToGoalParams p;
  p.clearance_cost = 255.0f;
  EXPECT_EQ(ctg.init(g, p, &err), Status::kInvalidArgument);
  EXPECT_NE(std::strstr(err.message, "clearance_cost"), nullptr) << err.message;
  p = CostToGoalParams();
  p.near_lethal_cost = 0.5f;
  EXPECT_EQ(ctg.init(g, p, &err), Status::kInvalidArgument);
  p = CostToGoalParams();
  p.clearance_m = -1.0f;
  EXPECT_EQ(ctg.init(g, p, &err), Status::kInvalidArgument);
  p = CostToGoalParams();
  p.inflate_m = 0.5f;  // more than the clearance
  p.clearance_m = 0.3f;
  EXPECT_EQ(ctg.init(g, p, &err), Status::kInvalidArgument);
  p = CostToGoalParams();
  p.far_lethal_cost = 255.0f;
  EXPECT_EQ(ctg.init(g, p, &err), Status::kInvalidArgument);
  p = CostToGoalParams();
  p.route_discount = 0.6f;
  EXPECT_EQ(ctg.init(g, p, &err), Status::kInvalidArgument);
  EXPECT_NE(std::strstr(err.message, "route_discount"), nullptr) << err.message;
  p = CostToGoalParams();
  p.unknown_like_seen_cells = -1;
  EXPECT_EQ(ctg.init(g, p, &err), Status::kInvalidArgument);
  EXPECT_NE(std::strstr(err.message, "unknown_like_seen_cells"), nullptr) << err.message;
}

TEST(CostToGoal, BadInputIsRefused) {
  static CostToGoal ctg;
  Error err;
  map::PolarGeometry g;
  ASSERT_EQ(map::make_polar_geometry(map::PolarGeometryParams(), &g, &err), Status::kOk);
  CostToGoalParams p;
  p.unknown_factor = 0.5f;
  EXPECT_EQ(ctg.init(g, p, &err), Status::kInvalidArgument);
  ASSERT_EQ(ctg.init(g, CostToGoalParams(), &err), Status::kOk);
  CostToGoalResult r;
  std::vector<uint8_t> cost(ctg.cell_count(), 1);
  EXPECT_EQ(ctg.solve(cost.data(), 0, 0, 1, 1, 1, &r, &err), Status::kInvalidArgument);  // not allocated
  ASSERT_EQ(ctg.allocate(&r, &err), Status::kOk);
  EXPECT_EQ(ctg.solve(cost.data(), 0, 0, NAN, 1, 1, &r, &err), Status::kInvalidArgument);
  std::vector<uint8_t> lethal(ctg.cell_count(), map::kCostLethal);
  EXPECT_EQ(ctg.solve(lethal.data(), 0, 0, 500, 0, 1, &r, &err), Status::kNoData);  // off the map: no way in
  // On the map, the goal's own cell is never lethal: it is reached, nothing else is.
  EXPECT_EQ(ctg.solve(lethal.data(), 0, 0, 3, 0, 1, &r, &err), Status::kOk);
  EXPECT_EQ(r.settled, 1);
  CostToGoal::release(&r);
}

}  // namespace
}  // namespace lagr::plan
