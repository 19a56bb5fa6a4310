// The short-range planner in constructed situations: open ground toward the goal (full speed
// ahead), a wall ahead (it turns away, never into it), a gap in a wall (it goes through), the goal
// behind (it turns round), the cost-to-goal field over the straight line, no dithering, no heap.
#include "plan/short_range_planner.h"

#include <cmath>
#include <vector>

#include <gtest/gtest.h>

#include "map/cost_model.h"
#include "test/support/alloc_counter.h"

namespace lagr::plan {
namespace {

struct Scene {
  TrajectorySet set;
  ObstacleGrid grid;
  ShortRangePlanner planner;
};

Scene* make_scene() {
  static Scene* s = nullptr;
  if (s == nullptr) s = new Scene;  // once per binary (its tables are large)
  return s;
}

// Flat ground seen everywhere within 6 m, plus obstacle points where wall(x, y) says.
template <typename Wall>
void see(ObstacleGrid* g, uint64_t t_us, Wall wall) {
  g->clear();
  g->recentre(0, 0);
  g->begin_frame();
  for (double y = -6; y < 6; y += 0.03) {
    for (double x = -6; x < 6; x += 0.03) {
      g->add_point(x, y, 0.0f);
      if (wall(x, y))
        for (float z = 0.1f; z < 0.8f; z += 0.1f) g->add_point(x, y, z);
    }
  }
  g->commit_frame(t_us);
}

class PlannerTest : public ::testing::Test {
 protected:
  void SetUp() override {
    s_ = make_scene();
    Error err;
    static bool ready = false;
    if (!ready) {
      ASSERT_EQ(s_->set.init(TrajectorySetParams(), &err), Status::kOk) << err.message;
      ObstacleGridParams gp;
      gp.confirm_frames = 1;  // the scenes are seen once
      ASSERT_EQ(s_->grid.init(gp, &err), Status::kOk) << err.message;
      ASSERT_EQ(s_->planner.init(&s_->set, ShortRangePlannerParams(), &err), Status::kOk) << err.message;
      ready = true;
    }
    s_->planner.reset();
    s_->planner.forget_stall_marks();
  }
  PlanResult plan(double gx, double gy, double yaw = 0) {
    msg::Pose2D pose;
    pose.yaw_rad = yaw;
    GoalField goal;
    goal.goal_x_m = gx;
    goal.goal_y_m = gy;
    return s_->planner.plan(pose, s_->grid, goal, 1000);
  }
  Scene* s_ = nullptr;
};

TEST_F(PlannerTest, OpenGroundTowardTheGoalIsFullSpeedAhead) {
  see(&s_->grid, 1000, [](double, double) { return false; });
  const PlanResult r = plan(30, 0);
  EXPECT_FALSE(r.score.collides);
  EXPECT_FLOAT_EQ(r.command.left_mps, 1.2f);
  EXPECT_FLOAT_EQ(r.command.right_mps, 1.2f);
  EXPECT_EQ(r.collision_free, s_->set.count());
}

TEST_F(PlannerTest, AWallAheadTurnsItAwayAndNothingChosenCrossesTheWall) {
  // A wall across the way 2 m ahead, 6 m wide; the goal straight beyond it.
  see(&s_->grid, 1000, [](double x, double y) { return x > 2.0 && x < 2.3 && std::fabs(y) < 3.0; });
  const PlanResult r = plan(30, 0);
  EXPECT_FALSE(r.score.collides);
  const Trajectory& t = s_->set.trajectory(r.index);
  // Not straight into it: the chosen maneuver turns or slows, and its end stays short of the wall.
  EXPECT_GT(std::fabs(t.left_mps - t.right_mps) + (1.2f - t.speed_mps), 0.1f);
  EXPECT_TRUE(!r.score.late_collision || r.score.collision_along_m > 1.5f);
  // Straight ahead at speed runs into it (beyond the commit distance: a late collision).
  std::vector<TrajectoryScore> scores(s_->set.count());
  s_->planner.reset();
  msg::Pose2D pose;
  GoalField goal;
  goal.goal_x_m = 30;
  s_->planner.plan(pose, s_->grid, goal, 1000, scores.data());
  const TrajectoryScore& straight = scores[s_->set.nearest(1.2f, 1.2f)];
  EXPECT_TRUE(straight.collides || straight.late_collision);
  EXPECT_NEAR(straight.collision_along_m, 2.0f - 0.35f, 0.1f);
}

TEST_F(PlannerTest, AGapInAWallIsDrivenThrough) {
  // A wall at x = 2.5 with a 1.4 m gap centred on y = 0.4; the goal beyond.
  see(&s_->grid, 1000, [](double x, double y) { return x > 2.5 && x < 2.8 && std::fabs(y - 0.4) > 0.7; });
  // Drive it in closed loop: replan every 0.1 s along the chosen arc (the planner's own model).
  msg::Pose2D pose;
  GoalField goal;
  goal.goal_x_m = 12;
  goal.goal_y_m = 0;
  s_->planner.reset();
  bool through = false;
  for (int k = 0; k < 80 && !through; ++k) {
    const PlanResult r = s_->planner.plan(pose, s_->grid, goal, 1000);
    ASSERT_FALSE(r.score.collides) << "step " << k;
    const Trajectory& t = s_->set.trajectory(r.index);
    const double dt = 0.1;
    pose.x_m += t.speed_mps * dt * std::cos(pose.yaw_rad + 0.5 * t.yaw_rate_radps * dt);
    pose.y_m += t.speed_mps * dt * std::sin(pose.yaw_rad + 0.5 * t.yaw_rate_radps * dt);
    pose.yaw_rad += t.yaw_rate_radps * dt;
    if (pose.x_m > 3.5) through = true;
  }
  EXPECT_TRUE(through) << "stuck at " << pose.x_m << ", " << pose.y_m;
  EXPECT_NEAR(pose.y_m, 0.4, 0.7);
}

TEST_F(PlannerTest, AGoalBehindTurnsItRound) {
  see(&s_->grid, 1000, [](double, double) { return false; });
  const PlanResult r = plan(-20, 0.5);
  const Trajectory& t = s_->set.trajectory(r.index);
  EXPECT_FALSE(r.score.collides);
  // It turns hard, to the goal's side (left: the goal is a little to the left of behind), by more
  // than a right angle, without running away from the goal.
  EXPECT_GT(t.end_yaw_rad, 1.5f) << "wheels " << t.left_mps << " " << t.right_mps;
  EXPECT_LT(t.end_x_m, 1.5f);
}

TEST_F(PlannerTest, ItDoesNotDitherBetweenEqualOptions) {
  // A post dead ahead: left and right round it are equally good. Replanning from the same pose
  // must keep the first choice.
  see(&s_->grid, 1000, [](double x, double y) { return std::hypot(x - 2.5, y) < 0.3; });
  const PlanResult first = plan(30, 0);
  for (int k = 0; k < 10; ++k) {
    msg::Pose2D pose;
    GoalField goal;
    goal.goal_x_m = 30;
    const PlanResult again = s_->planner.plan(pose, s_->grid, goal, 1000);
    EXPECT_EQ(again.index, first.index) << k;
  }
}

// Nosed into a pocket (scrub close on both sides and ahead): at first it may stand, pivot or
// creep, but none of those restarts the stall clock, so within a few seconds backing out is
// cheaper than any of them, and it does not come back to standing still once it has stalled long.
TEST_F(PlannerTest, StalledInAPocketItBacksOutWithinSeconds) {
  see(&s_->grid, 1000, [](double x, double y) {
    return (x > 0.55 && x < 0.9 && std::fabs(y) < 1.2) || (x > -1.2 && x < 0.9 && std::fabs(y) > 0.5 && std::fabs(y) < 0.9);
  });
  msg::Pose2D pose;
  GoalField goal;
  goal.goal_x_m = 30;
  s_->planner.reset();
  int reversed_at = -1;
  for (int k = 0; k < 100 && reversed_at < 0; ++k) {
    const PlanResult r = s_->planner.plan(pose, s_->grid, goal, 1000 + 100000ull * k);
    const Trajectory& t = s_->set.trajectory(r.index);
    ASSERT_LT(t.speed_mps, s_->planner.params().progress_mps) << "step " << k << ": there is no way forward";
    if (t.speed_mps < 0) reversed_at = k;
  }
  ASSERT_GE(reversed_at, 0) << "never backed out in 10 s";
  EXPECT_LT(reversed_at, 40) << "took " << reversed_at * 0.1 << " s";
}

// Closed loop: a cup open toward the robot, its bottom across the straight line to the goal. The
// robot drives in, and backing out alone brings it back: without stall marks it is still in the
// cup after 90 s. With them (the defaults) the place it stalls at grows dear until the way round
// the cup's side is cheaper, and it gets past the cup's bottom without touching a wall.
struct CupRun {
  bool passed = false;  // got beyond the cup's bottom
  double t_s = 0;       // when
  int marks = 0;
  bool hit_wall = false;
};

CupRun drive_out_of_the_cup(Scene* s, ShortRangePlanner* planner) {
  const auto cup = [](double x, double y) {
    const double ay = std::fabs(y);
    return (x > 2.6 && x < 2.9 && ay < 1.45) || (x > 0.4 && x < 2.9 && ay > 1.15 && ay < 1.45);
  };
  msg::Pose2D pose;
  GoalField goal;
  goal.goal_x_m = 30;
  CupRun run;
  for (int k = 0; k < 900; ++k) {
    const uint64_t now = 1000 + 100000ull * k;
    if (k % 100 == 0) see(&s->grid, now, cup);  // within the grid's memory
    const PlanResult r = planner->plan(pose, s->grid, goal, now);
    const Trajectory& t = s->set.trajectory(r.index);
    // 0.1 s of the chosen wheel speeds (differential drive, 0.6 m track).
    const double v = 0.5 * (t.left_mps + t.right_mps), w = (t.right_mps - t.left_mps) / 0.6;
    pose.yaw_rad += 0.5 * w * 0.1;
    pose.x_m += v * 0.1 * std::cos(pose.yaw_rad);
    pose.y_m += v * 0.1 * std::sin(pose.yaw_rad);
    pose.yaw_rad += 0.5 * w * 0.1;
    if (cup(pose.x_m, pose.y_m)) run.hit_wall = true;
    if (pose.x_m > 3.5) {
      run.passed = true;
      run.t_s = k * 0.1;
      break;
    }
  }
  run.marks = planner->stall_mark_count();
  return run;
}

TEST_F(PlannerTest, StallMarksTakeItOutOfACupThatBackingOutAloneDoesNot) {
  const CupRun with = drive_out_of_the_cup(s_, &s_->planner);
  EXPECT_TRUE(with.passed) << "still in the cup after 90 s, " << with.marks << " marks";
  EXPECT_FALSE(with.hit_wall);
  EXPECT_GE(with.marks, 1);
  ShortRangePlannerParams p;
  p.stall_mark_cost_m = 0;
  ShortRangePlanner without;
  Error err;
  ASSERT_EQ(without.init(&s_->set, p, &err), Status::kOk) << err.message;
  const CupRun alone = drive_out_of_the_cup(s_, &without);
  EXPECT_FALSE(alone.passed) << "got out in " << alone.t_s << " s without marks: the cup tests nothing";
  EXPECT_EQ(alone.marks, 0);
  printf("cup: out in %.1f s with %d stall marks; without marks still in after 90 s\n", with.t_s, with.marks);
}

TEST_F(PlannerTest, StallMarksCountAgainAtTheSamePlaceAndExpire) {
  ShortRangePlannerParams p;
  ShortRangePlanner pl;
  Error err;
  ASSERT_EQ(pl.init(&s_->set, p, &err), Status::kOk) << err.message;
  // Boxed in on every side: every maneuver collides, so it stalls where it stands.
  see(&s_->grid, 1000, [](double x, double y) { return std::hypot(x, y) > 0.9 && std::hypot(x, y) < 1.3; });
  msg::Pose2D pose;
  GoalField goal;
  goal.goal_x_m = 30;
  const int per_mark = static_cast<int>(std::lround(p.stall_mark_s * 10));  // planning cycles of 0.1 s
  int k = 0;
  for (; k <= 2 * per_mark + per_mark / 2; ++k) pl.plan(pose, s_->grid, goal, 1000 + 100000ull * k);
  ASSERT_EQ(pl.stall_mark_count(), 1) << "one place, marked twice";
  int at = -1;
  for (int i = 0; i < kMaxStallMarks; ++i)
    if (pl.stall_mark(i).t_us != 0) at = i;
  EXPECT_EQ(pl.stall_mark(at).count, 2);
  EXPECT_NEAR(pl.stall_mark(at).x_m, p.stall_mark_ahead_m, 1e-9) << "the mark is in front of it";
  for (; k <= 10 * per_mark; ++k) pl.plan(pose, s_->grid, goal, 1000 + 100000ull * k);
  EXPECT_EQ(pl.stall_mark(at).count, p.stall_mark_max_count) << "the count stops at the cap";
  EXPECT_EQ(pl.stall_mark_count(), 1);
  // A stop or a carry (reset) keeps the marks; after the memory they no longer charge.
  pl.reset();
  EXPECT_EQ(pl.stall_mark_count(), 1);
  TrajectoryScore scores[2048];
  ASSERT_LE(s_->set.count(), 2048);
  const uint64_t later = pl.stall_mark(at).t_us + static_cast<uint64_t>(p.stall_mark_memory_s * 1e6) + 1;
  pl.plan(pose, s_->grid, goal, pl.stall_mark(at).t_us, scores);
  // The stop ends where the robot stands, stall_mark_ahead_m behind the mark.
  EXPECT_NEAR(scores[s_->set.stop_index()].stall_mark,
              p.stall_mark_max_count * p.stall_mark_cost_m * (1 - p.stall_mark_ahead_m / p.stall_mark_radius_m), 1e-4);
  pl.reset();
  pl.plan(pose, s_->grid, goal, later, scores);
  EXPECT_EQ(scores[s_->set.stop_index()].stall_mark, 0.0f);
}

TEST_F(PlannerTest, TheLongRangeFieldOverridesTheStraightLine) {
  // No obstacle near; the cost-to-goal field says the way is to the left (a lethal band across
  // the straight line further on): the planner turns left although the goal is straight ahead.
  see(&s_->grid, 1000, [](double, double) { return false; });
  map::PolarGeometry g;
  Error err;
  ASSERT_EQ(map::make_polar_geometry(map::PolarGeometryParams(), &g, &err), Status::kOk);
  static CostToGoal ctg;
  ASSERT_EQ(ctg.init(g, CostToGoalParams(), &err), Status::kOk);
  CostToGoalResult r;
  ASSERT_EQ(ctg.allocate(&r, &err), Status::kOk);
  std::vector<uint8_t> cost(ctg.cell_count(), 8);
  for (int c = 0; c < ctg.cell_count(); ++c) {
    const float x = ctg.cell_dx_m(c), y = ctg.cell_dy_m(c);
    if (x > 4 && x < 8 && y < 6 && y > -40) cost[c] = map::kCostLethal;  // blocked ahead and right
  }
  ASSERT_EQ(ctg.solve(cost.data(), 0, 0, 20, 0, 1, &r, &err), Status::kOk);
  GoalField goal;
  goal.planner = &ctg;
  goal.result = &r;
  goal.goal_x_m = 20;
  msg::Pose2D pose;
  s_->planner.reset();
  const PlanResult out = s_->planner.plan(pose, s_->grid, goal, 1000);
  const Trajectory& t = s_->set.trajectory(out.index);
  EXPECT_GT(t.yaw_rate_radps, 0.2f) << "wheels " << t.left_mps << " " << t.right_mps;
  // The straight line alone would go straight.
  s_->planner.reset();
  EXPECT_FLOAT_EQ(plan(20, 0).command.left_mps, plan(20, 0).command.right_mps);
  EXPECT_FALSE(out.straight_line_fallback);
  // Closed all round (a ring of lethal cells 6-8 m out): the robot's own cell has no route and the
  // field is flat here, so it steers by the straight line: full speed at the goal, said so.
  for (int c = 0; c < ctg.cell_count(); ++c) {
    const float d = std::hypot(ctg.cell_dx_m(c), ctg.cell_dy_m(c));
    if (d > 6 && d < 8) cost[c] = map::kCostLethal;
  }
  ASSERT_EQ(ctg.solve(cost.data(), 0, 0, 20, 0, 1, &r, &err), Status::kOk);
  ASSERT_GE(ctg.cost_at(r, 0, 0), kUnreachable);
  s_->planner.reset();
  const PlanResult cut_off = s_->planner.plan(pose, s_->grid, goal, 1000);
  EXPECT_TRUE(cut_off.straight_line_fallback);
  EXPECT_FLOAT_EQ(cut_off.command.left_mps, 1.2f);
  EXPECT_FLOAT_EQ(cut_off.command.right_mps, 1.2f);
  CostToGoal::release(&r);
}

TEST_F(PlannerTest, PlanningAllocatesNothing) {
  see(&s_->grid, 1000, [](double x, double y) { return std::hypot(x - 2.5, y) < 0.3; });
  msg::Pose2D pose;
  GoalField goal;
  goal.goal_x_m = 30;
  testing::AllocCounter count;
  for (int k = 0; k < 5; ++k) s_->planner.plan(pose, s_->grid, goal, 1000);
  EXPECT_EQ(count.allocations(), 0u);
}

}  // namespace
}  // namespace lagr::plan
