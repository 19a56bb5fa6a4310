#include "platform/sim/sim_robot.h"

#include <cmath>
#include <cstring>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test/support/test_util.h"

#include "platform/sim/course_library.h"
#include "platform/sim/path_follower.h"
#include "platform/sim/sim_clock.h"
#include "test/support/alloc_counter.h"

namespace lagr::sim {
namespace {

// A flat test field: short grass, a tree at (20, 0), scrub east of x = 40 on the north strip, tall
// grass on the south strip, a hill at (20, -30).
const char kField[] =
    "lagr-course 1\n"
    "name field\n"
    "seed 5\n"
    "bounds -10 -45 80 25\n"
    "relief 0 30\n"
    "sun 180 50\n"
    "start 0 0 0\n"
    "goal 70 0\n"
    "reference : 0,0 70,0\n"
    "tree 20 0 10\n"
    "area scrub : 40,6 78,6 78,20 40,20\n"
    "area tall_grass : 40,-20 78,-20 78,-8 40,-8\n"
    "hill 20 -30 12 6\n";

std::unique_ptr<SimWorld> make_world(const char* text) {
  static Course course;
  Error err;
  EXPECT_EQ(parse_course(text, strlen(text), "field", &course, &err), Status::kOk) << err.message;
  std::unique_ptr<SimWorld> w(new SimWorld);
  EXPECT_EQ(w->init(course, &err), Status::kOk) << err.message;
  return w;
}

const SimWorld& field() {
  static std::unique_ptr<SimWorld> w = make_world(kField);
  return *w;
}

struct Rig {
  SimRobot robot;
  explicit Rig(const SimWorld& w, bool operator_on = false, uint64_t seed = 1) {
    SimRobotConfig cfg;
    cfg.seed = seed;
    cfg.safety_operator.enabled = operator_on;
    Error err;
    EXPECT_EQ(robot.init(&w, cfg, &err), Status::kOk) << err.message;
  }
  // Holds a command for `seconds`, refreshing it every 50 ms like a controller would.
  void drive(float left, float right, double seconds) {
    const uint64_t end = robot.now_us() + static_cast<uint64_t>(seconds * 1e6);
    while (robot.now_us() < end) {
      msg::WheelCommand c;
      c.t_us = robot.now_us();
      c.left_mps = left;
      c.right_mps = right;
      robot.command(c);
      robot.advance_to(robot.now_us() + 50000);
    }
  }
};

TEST(Vehicle, AcceleratesWithinItsLimitAndCapsItsSpeed) {
  Rig rig(field());
  rig.drive(3.0f, 3.0f, 0.5);
  EXPECT_NEAR(rig.robot.truth().left_wheel_mps, 0.5f, 0.02f);  // 1 m/s^2 for 0.5 s
  rig.drive(3.0f, 3.0f, 3.0);
  EXPECT_NEAR(rig.robot.truth().left_wheel_mps, 1.3f, 1e-4f);
  // Over the ground: 4% slip on short grass.
  EXPECT_NEAR(rig.robot.truth().speed_mps, 1.3f * 0.96f, 0.01f);
  EXPECT_NEAR(rig.robot.truth().y_m, 0.0, 1e-6);
}

TEST(Vehicle, TurnsAtTheRateItsWheelsGive) {
  Rig rig(field());
  rig.drive(-0.3f, 0.3f, 3.0);
  // 0.6 m/s difference over a 0.6 m track, less 4% slip: 0.96 rad/s.
  EXPECT_NEAR(rig.robot.truth().yaw_rate_radps, 0.96f, 0.01f);
  EXPECT_LT(std::hypot(rig.robot.truth().x_m, rig.robot.truth().y_m), 0.01);
}

TEST(Vehicle, TreeStopsItAndPressesTheBumper) {
  Rig rig(field());
  rig.drive(1.0f, 1.0f, 30.0);
  const VehicleState& s = rig.robot.truth();
  EXPECT_TRUE(s.contact);
  EXPECT_TRUE(rig.robot.safety().bumper_pressed);
  // The front face rests against the trunk: axle = 20 m - trunk radius - 0.30 m of body.
  const WorldObject& tree = field().objects()[0];
  EXPECT_NEAR(s.x_m, 20.0 - tree.collide_radius_m - 0.30, 0.02);
  EXPECT_EQ(s.speed_mps, 0.0f);
  // Backing away frees it.
  rig.drive(-0.5f, -0.5f, 2.0);
  EXPECT_FALSE(rig.robot.truth().contact);
  EXPECT_FALSE(rig.robot.safety().bumper_pressed);
}

// A robot started somewhere else on the field.
SimRobot* robot_at(const SimWorld& base, double x, double y, double yaw_deg, std::unique_ptr<SimWorld>* keep) {
  std::string text = kField;
  const size_t at = text.find("start 0 0 0");
  text.replace(at, 11, "start " + std::to_string(x) + " " + std::to_string(y) + " " + std::to_string(yaw_deg));
  *keep = make_world(text.c_str());
  (void)base;
  static SimRobot robot;
  SimRobotConfig cfg;
  cfg.safety_operator.enabled = false;
  Error err;
  EXPECT_EQ(robot.init(keep->get(), cfg, &err), Status::kOk) << err.message;
  return &robot;
}

void drive(SimRobot* r, float left, float right, double seconds) {
  const uint64_t end = r->now_us() + static_cast<uint64_t>(seconds * 1e6);
  while (r->now_us() < end) {
    msg::WheelCommand c;
    c.t_us = r->now_us();
    c.left_mps = left;
    c.right_mps = right;
    r->command(c);
    r->advance_to(r->now_us() + 50000);
  }
}

TEST(Vehicle, ScrubEntanglesItAndBackingOutFreesIt) {
  std::unique_ptr<SimWorld> w;
  SimRobot* r = robot_at(field(), 45, 0, 90, &w);  // scrub begins 6 m north
  drive(r, 1.0f, 1.0f, 20.0);
  const VehicleState& s = r->truth();
  EXPECT_GT(s.entangle, 0.99f);
  EXPECT_LT(std::fabs(s.speed_mps), 1e-3f);
  // The bumper went in less than the stop distance (0.8 m) plus the edge roughness.
  EXPECT_GT(s.y_m + 0.30, 5.4);
  EXPECT_LT(s.y_m + 0.30, 7.4);
  EXPECT_FALSE(s.contact);  // entangled, not blocked: the bumper is not pressed
  // The wheels turned further than the body moved: the encoders see the slip.
  EXPECT_GT(s.left_wheel_m, s.y_m + 2.0);
  const double stuck_y = s.y_m;
  drive(r, -0.5f, -0.5f, 8.0);
  EXPECT_LT(r->truth().entangle, 0.01f);
  EXPECT_LT(r->truth().y_m, stuck_y - 1.5);
}

TEST(Vehicle, TallGrassLetsItThroughSlowly) {
  std::unique_ptr<SimWorld> w;
  SimRobot* r = robot_at(field(), 45, -4, -90, &w);  // tall grass from y = -8 to -20
  drive(r, 1.3f, 1.3f, 8.0);
  const VehicleState& s = r->truth();
  EXPECT_EQ(s.surface, Surface::kTallGrass) << "at " << s.x_m << ", " << s.y_m;
  EXPECT_FALSE(s.contact);
  // Drag caps it at 70% of top speed, slip takes 10% more; the ground's little bumps a few %.
  EXPECT_LT(s.speed_mps, 1.3f * 0.7f * 0.9f + 0.01f);
  EXPECT_GT(s.speed_mps, 1.3f * 0.7f * 0.9f * 0.9f);
}

TEST(Vehicle, SlopesSlowItUphill) {
  std::unique_ptr<SimWorld> w;
  SimRobot* r = robot_at(field(), 20, -46 + 5, 90, &w);  // north up the hill's south flank
  drive(r, 1.3f, 1.3f, 3.0);
  float gx, gy;
  w->terrain().gradient(static_cast<float>(r->truth().x_m), static_cast<float>(r->truth().y_m), &gx, &gy);
  ASSERT_GT(gy, 0.1f) << "the test expects to be on the hill's flank";
  EXPECT_LT(r->truth().speed_mps, 1.3f * 0.96f * (1.0f - 1.6f * gy) + 0.05f);
  EXPECT_GT(r->truth().pitch_rad, -std::atan(gy) - 0.05f);
  EXPECT_LT(r->truth().pitch_rad, -std::atan(gy) + 0.05f);  // nose up: negative about +y
}

TEST(Vehicle, EstopBrakesToAHalt) {
  Rig rig(field());
  rig.drive(1.0f, 1.0f, 3.0);
  rig.robot.set_estop(true);
  rig.drive(1.0f, 1.0f, 0.4);
  EXPECT_EQ(rig.robot.truth().left_wheel_mps, 0.0f);  // 1 m/s at 3 m/s^2: stopped in 0.33 s
  EXPECT_TRUE(rig.robot.safety().estop_pressed);
}

TEST(Vehicle, DrivesStopWhenCommandsStopComing) {
  Rig rig(field());
  rig.drive(1.0f, 1.0f, 3.0);
  rig.robot.advance_to(rig.robot.now_us() + 2000000);  // no command for 2 s
  EXPECT_EQ(rig.robot.truth().left_wheel_mps, 0.0f);
}

TEST(Sensors, GpsNoiseDropoutsAndRate) {
  Rig rig(field(), false, 77);
  std::vector<double> ex, ey;
  int fixes = 0, no_fix = 0;
  uint64_t last_t = 0;
  double worst_gap_us = 0;
  LocalFrame f = rig.robot.local_frame();
  for (int k = 0; k < 2400; ++k) {  // 20 min standing still
    rig.robot.advance_to(rig.robot.now_us() + 500000);
    msg::GpsFix fix;
    while (rig.robot.pop_gps(&fix)) {
      ++fixes;
      if (last_t) worst_gap_us = std::fmax(worst_gap_us, static_cast<double>(fix.t_us - last_t));
      last_t = fix.t_us;
      if (fix.mode < 2) {
        ++no_fix;
        EXPECT_FALSE(fix.has_latlon);
        continue;
      }
      double e, n;
      f.to_local(fix.lat_deg, fix.lon_deg, &e, &n);
      ex.push_back(e - rig.robot.truth().x_m);
      ey.push_back(n - rig.robot.truth().y_m);
    }
  }
  EXPECT_EQ(fixes, 2400);  // 2 Hz
  EXPECT_EQ(worst_gap_us, 500000);
  EXPECT_GT(no_fix, 20);   // dropouts happen (about 4% of the time)
  EXPECT_LT(no_fix, 400);
  double s2 = 0;
  for (size_t i = 0; i < ex.size(); ++i) s2 += ex[i] * ex[i] + ey[i] * ey[i];
  const double rms = std::sqrt(s2 / ex.size());
  EXPECT_GT(rms, 1.0);  // 1-3 m, the figure the brief asks for
  EXPECT_LT(rms, 3.5);
  // Successive errors are correlated (the walk), not white.
  double same = 0;
  for (size_t i = 1; i < ex.size(); ++i) same += ex[i] * ex[i - 1];
  EXPECT_GT(same / ex.size(), 0.5 * s2 / ex.size() / 2);
}

TEST(Sensors, ImuSeesGravityAndTheTurn) {
  Rig rig(field());
  rig.robot.advance_to(1000000);
  msg::ImuSample imu;
  int n = 0;
  double az = 0;
  while (rig.robot.pop_imu(&imu)) {
    az += imu.accel_mps2[2];
    ++n;
  }
  EXPECT_EQ(n, 100);  // 100 Hz
  EXPECT_NEAR(az / n, 9.81, 0.2);
  rig.drive(-0.3f, 0.3f, 3.0);
  while (rig.robot.pop_imu(&imu)) {
  }
  rig.drive(-0.3f, 0.3f, 1.0);
  double gz = 0;
  n = 0;
  while (rig.robot.pop_imu(&imu)) {
    gz += imu.gyro_radps[2];
    ++n;
  }
  EXPECT_NEAR(gz / n, rig.robot.truth().yaw_rate_radps, 0.02);
  EXPECT_TRUE(imu.has_orientation);
  EXPECT_NEAR(std::remainder(imu.yaw_rad - rig.robot.truth().yaw_rad, 2 * M_PI), 0.0, 0.25);  // within ~4 sigma
}

TEST(Sensors, OdometryCountsWheelTravel) {
  Rig rig(field());
  rig.drive(1.0f, 1.0f, 10.0);
  const msg::WheelOdometry o = rig.robot.odometry();
  const VehicleState& s = rig.robot.truth();
  EXPECT_NEAR(o.left_m, s.left_wheel_m, 0.04 * s.left_wheel_m);  // scale error ~1%
  EXPECT_GT(s.left_wheel_m, s.x_m * 1.03);  // the wheels rolled 4% further than the body went
  EXPECT_NEAR(o.left_mps, 1.0f, 0.05f);
}

TEST(SafetyOperator, CollisionCountsAndCarriesTheRobotBack) {
  Rig rig(field(), true);
  rig.drive(1.0f, 1.0f, 40.0);  // into the tree at x = 20
  const RunStats& st = rig.robot.stats();
  ASSERT_GE(st.interventions, 1);
  EXPECT_EQ(st.log[0].kind, InterventionKind::kCollision);
  EXPECT_NEAR(st.log[0].x_m, 19.4, 0.3);
  // Carried 4 m back along the reference path, then drove into the tree again, and again.
  EXPECT_GE(st.collisions, 2);
  EXPECT_GT(st.distance_m, 19.0 + 3.0);
  EXPECT_EQ(rig.robot.trajectory()[rig.robot.trajectory_count() - 1].after_carry ||
                rig.robot.trajectory_count() > 10,
            true);
}

TEST(SafetyOperator, NoProgressFor20sIsAnIntervention) {
  Rig rig(field(), true);
  rig.robot.advance_to(19000000);
  EXPECT_EQ(rig.robot.stats().interventions, 0);
  rig.robot.advance_to(21000000);
  EXPECT_EQ(rig.robot.stats().interventions, 1);
  EXPECT_EQ(rig.robot.stats().stuck, 1);
  // Turning in place is no progress either.
  rig.drive(-0.3f, 0.3f, 20.5);
  EXPECT_EQ(rig.robot.stats().stuck, 2);
}

// A reference path that loops south round a clearing with no outlet: a robot stuck in the
// clearing lies nearest the end of the path's last leg, 8 m from the goal, but is carried back to
// where the path is as far from the goal as it was.
TEST(SafetyOperator, ACarryNeverTakesTheRobotNearerTheGoal) {
  const char kLoop[] =
      "lagr-course 1\n"
      "name loop\n"
      "seed 5\n"
      "bounds -10 -50 110 30\n"
      "relief 0 30\n"
      "sun 180 50\n"
      "start 0 0 0\n"
      "goal 100 0\n"
      "reference : 0,0 20,-40 80,-40 100,0\n";
  static std::unique_ptr<SimWorld> w = make_world(kLoop);
  Course course = w->course();
  SafetyOperator op;
  OperatorParams p;
  VehicleState s;
  op.init(&course, p, s, 0);
  // Stuck at (70, 10), in the clearing: 31.6 m from the goal, 19 m from the last leg.
  s.x_m = 70;
  s.y_m = 10;
  double x = 0, y = 0, yaw = 0;
  bool carried = false;
  for (uint64_t t = 0; t <= 21000000 && !carried; t += 100000) {
    op.account(t, 0.0, s);
    carried = op.watch(t, s, &x, &y, &yaw);
  }
  ASSERT_TRUE(carried);
  const double robot_goal = std::hypot(100 - 70, 0 - 10), carried_goal = std::hypot(100 - x, 0 - y);
  printf("stuck %.1f m from the goal, carried to (%.1f, %.1f), %.1f m from it\n", robot_goal, x, y, carried_goal);
  EXPECT_GE(carried_goal, robot_goal);  // before: 4 m behind (98, -4), 8 m from the goal
  // ...and no further back than reset_back_m behind the first such point: on the last leg.
  EXPECT_LE(carried_goal, robot_goal + p.reset_back_m + 0.5);
  EXPECT_NEAR(y, -40.0 + 2.0 * (x - 80.0), 0.1);
  EXPECT_GE(x, 80.0);
}

// The goal is a GPS waypoint: a robot that stops within the fix's error of it has arrived, one
// that drives past at that distance, stops further out, or is held by an obstacle has not.
TEST(SafetyOperator, ARobotThatStopsWithinTheGpsCircleHasArrived) {
  Course course = field().course();  // the goal at (70, 0)
  const OperatorParams p;
  // Holds the state for 3 s, 100 ms steps; returns the stats.
  auto hold = [&](double x, float speed, bool contact) {
    SafetyOperator op;
    VehicleState s;
    op.init(&course, p, s, 0);
    s.x_m = x;
    s.speed_mps = speed;
    s.contact = contact;
    double cx, cy, cyaw;
    for (uint64_t t = 100000; t <= 3000000; t += 100000) {
      op.account(t, speed * 0.1, s);
      if (op.watch(t, s, &cx, &cy, &cyaw)) break;
    }
    return op.stats();
  };
  const RunStats rest3 = hold(67.0, 0.0f, false);  // 3 m short, at rest
  EXPECT_TRUE(rest3.reached_goal);
  EXPECT_EQ(rest3.goal_time_us, 100000u);  // when it came to rest
  EXPECT_FALSE(hold(65.5, 0.0f, false).reached_goal);    // 4.5 m short
  EXPECT_FALSE(hold(67.0, 0.3f, false).reached_goal);    // still creeping
  EXPECT_FALSE(hold(67.0, 0.0f, true).reached_goal);     // against something
  const RunStats pass = hold(68.5, 1.0f, false);          // within 2 m: reached however it moves
  EXPECT_TRUE(pass.reached_goal);
  EXPECT_EQ(pass.goal_time_us, 100000u);
}

TEST(SimRobot, FollowingTheReferencePathReachesTheGoalWithoutIntervention) {
  LAGR_SKIP_UNDER_EMULATION();
  for (const char* name : {"wooded-path", "cul-de-sac"}) {
    SCOPED_TRACE(name);
    static Course c;
    Error err;
    ASSERT_EQ(load_course(name, &c, &err), Status::kOk);
    std::unique_ptr<SimWorld> w(new SimWorld);
    ASSERT_EQ(w->init(c, &err), Status::kOk);
    SimRobot robot;
    SimRobotConfig cfg;
    ASSERT_EQ(robot.init(w.get(), cfg, &err), Status::kOk);
    PathFollower follower;
    follower.init(&w->course(), PathFollowerParams());
    while (!robot.stats().reached_goal && robot.now_us() < 600000000) {
      robot.command(follower.command(robot.truth_pose(), robot.now_us()));
      robot.advance_to(robot.now_us() + 100000);
    }
    const RunStats& st = robot.stats();
    EXPECT_TRUE(st.reached_goal);
    EXPECT_EQ(st.interventions, 0);
    printf("%s: goal in %.1f s, %.1f m driven, %d interventions\n", name, st.goal_time_us * 1e-6, st.distance_m,
           st.interventions);
  }
}

TEST(SimRobot, SameSeedSameRunOtherSeedOtherNoise) {
  const auto run = [](uint64_t seed) {
    Rig rig(field(), true, seed);
    std::vector<double> out;
    for (int k = 0; k < 100; ++k) {
      rig.drive(0.8f, 1.0f, 0.3);
      msg::GpsFix fix;
      while (rig.robot.pop_gps(&fix)) out.push_back(fix.lat_deg);
      msg::ImuSample imu;
      while (rig.robot.pop_imu(&imu)) out.push_back(imu.gyro_radps[2]);
      out.push_back(rig.robot.truth().x_m);
      out.push_back(rig.robot.odometry().left_m);
    }
    return out;
  };
  const std::vector<double> a = run(3), b = run(3), c = run(4);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
}

TEST(SimRobot, SteppingDoesNotTouchTheHeap) {
  Rig rig(field(), true);
  rig.drive(1.0f, 1.0f, 0.5);
  testing::AllocCounter count;
  rig.drive(1.0f, 0.9f, 30.0);
  msg::GpsFix fix;
  while (rig.robot.pop_gps(&fix)) {
  }
  EXPECT_EQ(count.allocations(), 0u);
}

TEST(SimClock, LockstepAdvancesTheWorldAndRealtimeWaits) {
  Rig rig(field());
  SimClock fast(&rig.robot, false);
  fast.sleep_until_us(2000000);
  EXPECT_EQ(fast.now_us(), 2000000u);
  SimClock slow(&rig.robot, true);
  slow.sleep_until_us(2010000);  // anchors
  timespec t0, t1;
  clock_gettime(CLOCK_MONOTONIC, &t0);
  slow.sleep_until_us(2110000);
  clock_gettime(CLOCK_MONOTONIC, &t1);
  const double waited_ms = (t1.tv_sec - t0.tv_sec) * 1e3 + (t1.tv_nsec - t0.tv_nsec) * 1e-6;
  EXPECT_GT(waited_ms, 95.0);
  EXPECT_LT(waited_ms, 400.0);  // generous: the machine is shared
}

}  // namespace
}  // namespace lagr::sim
