#include "map/polar_map.h"

#include <cmath>
#include <cstring>
#include <memory>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "test/support/alloc_counter.h"
#include "test/support/test_util.h"

namespace lagr::map {
namespace {

constexpr uint64_t kSecond = 1000000;

std::unique_ptr<PolarMap> make_map(const PolarMapParams& mp = PolarMapParams{}) {
  PolarGeometry g;
  Error err;
  EXPECT_EQ(make_polar_geometry(PolarGeometryParams{}, &g, &err), Status::kOk);
  auto m = std::make_unique<PolarMap>();
  EXPECT_EQ(m->init(g, mp, &err), Status::kOk) << err.message;
  return m;
}

msg::Pose2D pose(double x, double y, double yaw) {
  msg::Pose2D p;
  p.x_m = x;
  p.y_m = y;
  p.yaw_rad = yaw;
  return p;
}

EnergyPoint energy(float x, float y, TerrainClass k, float e = 1.0f) {
  EnergyPoint p;
  p.x_m = x;
  p.y_m = y;
  p.q[k] = e;
  return p;
}

uint32_t mass(const MapCell& c) {
  uint32_t m = 0;
  for (int k = 0; k < kTerrainClasses; ++k) m += c.classifier_q8[k] + c.stereo_q8[k];
  return m;
}

TEST(PolarMap, FoldsHeadingInAtInsertion) {
  auto m = make_map();
  Error err;
  // The robot at the origin facing north sees a point 5 m ahead: that is 5 m north in the map.
  const EnergyPoint p = energy(5, 0, kGround, 0.5f);
  InsertStats st;
  ASSERT_EQ(m->insert_energies(pose(0, 0, M_PI / 2), kSecond, &p, 1, &st, &err), Status::kOk) << err.message;
  EXPECT_EQ(st.inserted, 1);
  const int cell = m->cell_at(0, 5);
  ASSERT_GE(cell, 0);
  EXPECT_EQ(cell / m->bins(), 20);       // 5 m / 0.25 m
  EXPECT_EQ(cell % m->bins(), 90 / 2);   // bearing 90 deg, 2 deg bins
  const MapCell& c = m->cell(cell);
  EXPECT_EQ(c.classifier_q8[kGround], 128);  // 0.5 in Q8.8
  EXPECT_NEAR(c.x_m, 0, 1e-5);
  EXPECT_NEAR(c.y_m, 5, 1e-5);
  // Facing west, the same world point is 5 m to the right (y = -5 in the vehicle frame).
  const EnergyPoint q = energy(0, -5, kGround, 0.5f);
  ASSERT_EQ(m->insert_energies(pose(0, 0, M_PI), kSecond, &q, 1, &st, &err), Status::kOk);
  EXPECT_EQ(m->cell(cell).classifier_q8[kGround], 256);
}

TEST(PolarMap, KeepsContentAtItsWorldPositionWhileTheRobotDrives) {
  auto m = make_map();
  Error err;
  const float kObstacleX = 30.0f, kObstacleY = 4.0f;
  const EnergyPoint p = energy(kObstacleX, kObstacleY, kObstacle);
  ASSERT_EQ(m->insert_energies(pose(0, 0, 0), kSecond, &p, 1, nullptr, &err), Status::kOk);
  // Sub-cell moves do not re-project.
  EXPECT_FALSE(m->follow(pose(0.2, 0, 0)));
  EXPECT_EQ(m->stats().reprojections, 0u);
  int reprojections = 0;
  for (int step = 1; step <= 500; ++step) {  // 50 m east in 10 cm steps, past the obstacle
    reprojections += m->follow(pose(0.1 * step, 0, 0)) ? 1 : 0;
    const int cell = m->cell_at(kObstacleX, kObstacleY);
    ASSERT_GE(cell, 0) << "step " << step;
    const MapCell& c = m->cell(cell);
    ASSERT_EQ(c.classifier_q8[kObstacle], 256) << "step " << step << ": content lost or moved";
    ASSERT_NEAR(c.x_m, kObstacleX, 1e-4);
    ASSERT_NEAR(c.y_m, kObstacleY, 1e-4);
  }
  // One re-projection each time the robot is more than a cell (0.25 m) from the centre.
  EXPECT_EQ(reprojections, 166);
  EXPECT_NEAR(m->centre_x_m(), 49.8, 1e-9);
  EXPECT_EQ(m->stats().cells_dropped, 0u);
  // Far away the content drops off the map edge and is counted.
  m->follow(pose(400, 0, 0));
  EXPECT_EQ(m->stats().cells_dropped, 1u);
  EXPECT_EQ(m->cell_at(kObstacleX, kObstacleY), -1);
}

TEST(PolarMap, ReprojectionMergesByMass) {
  auto m = make_map();
  Error err;
  // Two contents 0.3 m apart in the same far cell stay one cell; near the robot they would split.
  const EnergyPoint pts[2] = {energy(150, 0.0f, kGround), energy(150, 0.3f, kObstacle)};
  ASSERT_EQ(m->insert_energies(pose(0, 0, 0), kSecond, pts, 2, nullptr, &err), Status::kOk);
  const int cell = m->cell_at(150, 0.15);
  EXPECT_EQ(m->cell(cell).classifier_q8[kGround], 256);
  EXPECT_EQ(m->cell(cell).classifier_q8[kObstacle], 256);
  EXPECT_NEAR(m->cell(cell).y_m, 0.15, 1e-4);  // mass-weighted mean
  ASSERT_TRUE(m->follow(pose(20, 0, 0)));
  const MapCell& c = m->cell(m->cell_at(150, 0.15));
  EXPECT_EQ(mass(c), 512u) << "re-projection conserves mass";
  EXPECT_NEAR(c.y_m, 0.15, 1e-4);
}

TEST(PolarMap, HistogramsAgeWithTheHalfLife) {
  PolarMapParams mp;
  mp.half_life_s = 10;
  auto m = make_map(mp);
  Error err;
  const EnergyPoint p = energy(3, 0, kGround);
  ASSERT_EQ(m->insert_energies(pose(0, 0, 0), kSecond, &p, 1, nullptr, &err), Status::kOk);
  const int cell = m->cell_at(3, 0);
  EXPECT_EQ(m->cost(cell, kSecond), 8);  // ground
  // One half-life later a second observation finds the first halved: 128 + 256.
  ASSERT_EQ(m->insert_energies(pose(0, 0, 0), 11 * kSecond, &p, 1, nullptr, &err), Status::kOk);
  EXPECT_EQ(m->cell(cell).classifier_q8[kGround], 128 + 256);
  // Read-outs age too: 1.5 obs needs 1.6 half-lives to fall below min_mass_obs = 0.5, then unknown.
  EXPECT_EQ(m->cost(cell, 11 * kSecond + 15 * kSecond), 8);
  EXPECT_EQ(m->cost(cell, 11 * kSecond + 17 * kSecond), kCostUnknown);
  // After 8 half-lives the cell is forgotten entirely on the next touch.
  const EnergyPoint far_later = energy(3, 0, kObstacle);
  ASSERT_EQ(m->insert_energies(pose(0, 0, 0), 100 * kSecond, &far_later, 1, nullptr, &err), Status::kOk);
  EXPECT_EQ(m->cell(cell).classifier_q8[kGround], 0);
  EXPECT_EQ(m->cell(cell).classifier_q8[kObstacle], 256);
}

TEST(PolarMap, SaturatesWithoutDistortingProportions) {
  auto m = make_map();
  Error err;
  std::vector<EnergyPoint> pts(5000);
  for (auto& p : pts) {
    p = energy(100, 0, kGround, 0.75f);
    p.q[kObstacle] = 0.25f;
  }
  for (int round = 0; round < 10; ++round) {
    ASSERT_EQ(m->insert_energies(pose(0, 0, 0), kSecond, pts.data(), static_cast<int>(pts.size()), nullptr, &err),
              Status::kOk);
  }
  const MapCell& c = m->cell(m->cell_at(100, 0));
  EXPECT_GT(c.classifier_q8[kGround], 32767);  // close to full, never wrapped
  EXPECT_NEAR(static_cast<double>(c.classifier_q8[kObstacle]) / c.classifier_q8[kGround], 1.0 / 3.0, 0.01);
}

TEST(PolarMap, CostModelBlendsStereoOverClassifier) {
  auto m = make_map();
  Error err;
  EXPECT_EQ(m->cost(m->cell_at(7, 7), kSecond), kCostUnknown);
  const EnergyPoint cls[2] = {energy(8, 0, kSuperObstacle), energy(0, 8, kSuperGround)};
  ASSERT_EQ(m->insert_energies(pose(0, 0, 0), kSecond, cls, 2, nullptr, &err), Status::kOk);
  EXPECT_EQ(m->cost(m->cell_at(8, 0), kSecond), kCostLethal);
  EXPECT_EQ(m->cost(m->cell_at(0, 8), kSecond), 1);
  // Stereo says the "obstacle" is ground: one stereo label weighs 4 classifier observations.
  StereoPoint s;
  s.x_m = 8;
  s.label = kGround;
  ASSERT_EQ(m->insert_stereo(pose(0, 0, 0), kSecond, &s, 1, nullptr, &err), Status::kOk);
  // h = {ground 4, super-obstacle 1}: lethal share 0.2 < 0.5, cost (4 * 8 + 1 * 254) / 5 = 57.2.
  EXPECT_EQ(m->cost(m->cell_at(8, 0), kSecond), 57);
  std::vector<uint8_t> grid(m->cell_count());
  m->cost_grid(kSecond, grid.data());
  EXPECT_EQ(grid[m->cell_at(8, 0)], 57);
  int known = 0;
  for (uint8_t v : grid) known += v != kCostUnknown;
  EXPECT_EQ(known, 2);
}

// "Obstacle" (one not filling the window: a mixed window) is dear, not lethal, from the classifier
// and from stereo; "super-obstacle" is lethal; with obstacle_lethal both are, as before.
TEST(PolarMap, ObstacleIsDearAndOnlySuperObstacleLethal) {
  for (const bool obstacle_lethal : {false, true}) {
    SCOPED_TRACE(obstacle_lethal);
    PolarMapParams p;
    p.cost.obstacle_lethal = obstacle_lethal;
    auto m = make_map(p);
    Error err;
    const EnergyPoint cls[2] = {energy(8, 0, kObstacle), energy(0, 8, kSuperObstacle)};
    ASSERT_EQ(m->insert_energies(pose(0, 0, 0), kSecond, cls, 2, nullptr, &err), Status::kOk);
    EXPECT_EQ(m->cost(m->cell_at(8, 0), kSecond), obstacle_lethal ? kCostLethal : 254);
    EXPECT_EQ(m->cost(m->cell_at(0, 8), kSecond), kCostLethal);
    StereoPoint s[2];
    s[0].x_m = -8;
    s[0].label = kObstacle;
    s[1].y_m = -8;
    s[1].label = kSuperObstacle;
    ASSERT_EQ(m->insert_stereo(pose(0, 0, 0), kSecond, s, 2, nullptr, &err), Status::kOk);
    EXPECT_EQ(m->cost(m->cell_at(-8, 0), kSecond), obstacle_lethal ? kCostLethal : 254);
    EXPECT_EQ(m->cost(m->cell_at(0, -8), kSecond), kCostLethal);
    // Obstacle and ground, half each: (254 + 8) / 2 = 131, or lethal (a share of 0.5).
    const EnergyPoint mixed[2] = {energy(-5, -5, kObstacle), energy(-5, -5, kGround)};
    ASSERT_EQ(m->insert_energies(pose(0, 0, 0), kSecond, mixed, 2, nullptr, &err), Status::kOk);
    EXPECT_EQ(m->cost(m->cell_at(-5, -5), kSecond), obstacle_lethal ? kCostLethal : 131);
    // Super-obstacle at 0.5 of the mass is lethal either way.
    const EnergyPoint half[2] = {energy(5, -5, kSuperObstacle), energy(5, -5, kGround)};
    ASSERT_EQ(m->insert_energies(pose(0, 0, 0), kSecond, half, 2, nullptr, &err), Status::kOk);
    EXPECT_EQ(m->cost(m->cell_at(5, -5), kSecond), kCostLethal);
  }
}

TEST(PolarMap, RejectsBadBatchesWhole) {
  auto m = make_map();
  Error err;
  EnergyPoint pts[3] = {energy(5, 0, kGround), energy(6, 0, kGround), energy(7, 0, kGround)};
  pts[2].y_m = NAN;
  EXPECT_EQ(m->insert_energies(pose(0, 0, 0), kSecond, pts, 3, nullptr, &err), Status::kInvalidArgument);
  EXPECT_NE(strstr(err.message, "point 2"), nullptr) << err.message;
  EXPECT_EQ(mass(m->cell(m->cell_at(5, 0))), 0u) << "nothing of a rejected batch is kept";
  pts[2].y_m = 0;
  pts[1].q[kObstacle] = 1.5f;
  EXPECT_EQ(m->insert_energies(pose(0, 0, 0), kSecond, pts, 3, nullptr, &err), Status::kInvalidArgument);
  EXPECT_NE(strstr(err.message, "point 1 class 3 q 1.5"), nullptr) << err.message;
  pts[1].q[kObstacle] = 0;
  pts[0].x_m = 5000;
  EXPECT_EQ(m->insert_energies(pose(0, 0, 0), kSecond, pts, 3, nullptr, &err), Status::kInvalidArgument);
  EXPECT_EQ(m->insert_energies(pose(NAN, 0, 0), kSecond, pts + 1, 1, nullptr, &err), Status::kInvalidArgument);
  EXPECT_EQ(m->insert_energies(pose(0, 0, 0), kSecond, nullptr, 4, nullptr, &err), Status::kInvalidArgument);
  StereoPoint s;
  s.label = 7;
  EXPECT_EQ(m->insert_stereo(pose(0, 0, 0), kSecond, &s, 1, nullptr, &err), Status::kInvalidArgument);
  EXPECT_NE(strstr(err.message, "label 7"), nullptr) << err.message;
  PolarMap uninit;
  EXPECT_EQ(uninit.insert_stereo(pose(0, 0, 0), kSecond, &s, 1, nullptr, &err), Status::kInvalidArgument);
  // Off-map points are counted, not errors.
  const EnergyPoint far = energy(300, 0, kGround);
  InsertStats st;
  EXPECT_EQ(m->insert_energies(pose(0, 0, 0), kSecond, &far, 1, &st, &err), Status::kOk);
  EXPECT_EQ(st.off_map, 1);
  EXPECT_EQ(st.inserted, 0);
}

TEST(PolarMap, ReadsItsConfigAndRejectsSentinelCosts) {
  static Config cfg;
  Error err;
  const char text[] = "[map]\nhalf_life_s = 12\ncost_ground = 20\nstereo_weight = 2\nobstacle_lethal = true\n";
  ASSERT_EQ(cfg.parse(text, sizeof text - 1, "m.conf", &err), Status::kOk);
  PolarMapParams p;
  ASSERT_EQ(read_polar_map_params(&cfg, &p, &err), Status::kOk) << err.message;
  EXPECT_EQ(cfg.check_all_used(&err), Status::kOk) << err.message;
  EXPECT_EQ(p.half_life_s, 12);
  EXPECT_EQ(p.cost.class_cost[kGround], 20);
  EXPECT_EQ(p.cost.stereo_weight, 2);
  EXPECT_TRUE(p.cost.obstacle_lethal);
  const char bad[] = "[map]\ncost_obstacle = 255\n";
  ASSERT_EQ(cfg.parse(bad, sizeof bad - 1, "m.conf", &err), Status::kOk);
  EXPECT_EQ(read_polar_map_params(&cfg, &p, &err), Status::kInvalidArgument);
  EXPECT_NE(strstr(err.message, "m.conf:2: map.cost_obstacle = 255 is outside [1, 254]"), nullptr) << err.message;
}

TEST(PolarMap, FrameLoopMakesNoHeapAllocation) {
  auto m = make_map();
  Error err;
  const uint64_t seed = lagr::testing::test_seed(31);
  SCOPED_TRACE(lagr::testing::seed_trace(seed));
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  std::vector<EnergyPoint> pts(4000);
  std::vector<StereoPoint> sp(1000);
  for (auto& p : pts) {
    p.x_m = 100 * std::fabs(u(rng));
    p.y_m = 100 * u(rng);
    for (float& e : p.q) e = std::fabs(u(rng));
  }
  for (auto& s : sp) {
    s.x_m = 10 * std::fabs(u(rng));
    s.y_m = 5 * u(rng);
    s.label = static_cast<uint8_t>(rng() % kTerrainClasses);
  }
  std::vector<uint8_t> grid(m->cell_count());
  lagr::testing::AllocCounter count;
  for (int frame = 0; frame < 20; ++frame) {
    const msg::Pose2D p = pose(0.3 * frame, 0.1 * frame, 0.05 * frame);
    const uint64_t t = kSecond + frame * 100000ull;
    ASSERT_EQ(m->insert_energies(p, t, pts.data(), static_cast<int>(pts.size()), nullptr, &err), Status::kOk);
    ASSERT_EQ(m->insert_stereo(p, t, sp.data(), static_cast<int>(sp.size()), nullptr, &err), Status::kOk);
    m->cost_grid(t, grid.data());
  }
  EXPECT_EQ(count.allocations(), 0u);
  EXPECT_GE(m->stats().reprojections, 19u);
}

}  // namespace
}  // namespace lagr::map
