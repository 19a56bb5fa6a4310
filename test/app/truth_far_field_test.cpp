// The diagnostic far field: the classifier's points, or a dense fan of its own, re-labelled with
// the simulated world's truth about the robot's true pose.
#include "app/truth_far_field.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <memory>

#include "platform/sim/course.h"

namespace lagr::app {
namespace {

// A field of short grass with a scrub square 20-30 m east of the start and a rock at (10, 5).
const char kField[] =
    "lagr-course 1\n"
    "name truth-field\n"
    "seed 3\n"
    "bounds -10 -30 60 30\n"
    "relief 0 30\n"
    "sun 180 50\n"
    "start 0 0 0\n"
    "goal 50 0\n"
    "area scrub : 20,-5 30,-5 30,5 20,5\n"
    "rock 10 5 0.5\n"
    "reference : 0,0 50,0\n";

const sim::SimWorld& world() {
  static std::unique_ptr<sim::SimWorld> w = [] {
    static sim::Course course;
    Error err;
    EXPECT_EQ(sim::parse_course(kField, strlen(kField), "field", &course, &err), Status::kOk) << err.message;
    std::unique_ptr<sim::SimWorld> p(new sim::SimWorld);
    EXPECT_EQ(p->init(course, &err), Status::kOk) << err.message;
    return p;
  }();
  return *w;
}

// The classifier stand-in: fixed points, every one "ground".
class FixedPoints : public control::FarFieldClassifier {
 public:
  const char* name() const override { return "fixed"; }
  Status process(int, ConstImageU8, const stereo::StereoSupervisor&, uint64_t, map::EnergyPoint* out, int cap,
                 int* count, control::FarFieldStats* stats, Error*) override {
    int n = 0;
    for (const auto& xy : kPoints) {
      if (n == cap) break;
      map::EnergyPoint& p = out[n++];
      p.x_m = xy[0];
      p.y_m = xy[1];
      for (float& q : p.q) q = 0;
      p.q[msg::kGround] = 1;
    }
    *count = n;
    if (stats != nullptr) stats->points = n;
    ++calls;
    return Status::kOk;
  }
  static constexpr float kPoints[4][2] = {{25, 0}, {10, 5}, {12, -8}, {40, 10}};
  int calls = 0;
};

int argmax(const map::EnergyPoint& p) {
  int k = 0;
  for (int c = 1; c < msg::kTerrainClassCount; ++c)
    if (p.q[c] > p.q[k]) k = c;
  return k;
}

TEST(TruthFarField, WorldClassesAtPoints) {
  EXPECT_EQ(TruthFarField::truth_class(world(), 25, 0), msg::kSuperObstacle);   // scrub
  EXPECT_EQ(TruthFarField::truth_class(world(), 10, 5), msg::kSuperObstacle);   // the rock
  EXPECT_EQ(TruthFarField::truth_class(world(), 12, -8), msg::kSuperGround);    // short grass
  EXPECT_EQ(TruthFarField::truth_class(world(), 40, 10), msg::kSuperGround);
}

TEST(TruthFarField, RelabelsTheClassifiersPointsAboutTheTruePose) {
  FixedPoints inner;
  sim::VehicleState truth;  // at the start, facing east: vehicle x is world x
  TruthFarField f;
  f.init(&inner, &world(), &truth, TruthFarFieldMode::kAtClassifierPoints);
  stereo::StereoSupervisor sup;
  map::EnergyPoint out[16];
  int n = 0;
  control::FarFieldStats st;
  ASSERT_EQ(f.process(0, ConstImageU8(), sup, 0, out, 16, &n, &st, nullptr), Status::kOk);
  EXPECT_EQ(inner.calls, 1);  // the learned far field still runs (it trains and is scored)
  ASSERT_EQ(n, 4);
  EXPECT_EQ(argmax(out[0]), msg::kSuperObstacle);
  EXPECT_EQ(argmax(out[1]), msg::kSuperObstacle);
  EXPECT_EQ(argmax(out[2]), msg::kSuperGround);
  EXPECT_EQ(argmax(out[3]), msg::kSuperGround);
  EXPECT_FLOAT_EQ(out[0].x_m, 25.0f);  // the points stay where they were, in the vehicle frame
  // Turned to face north from (25, -25): vehicle (25, 0) is world (25, 0), in the scrub;
  // vehicle (12, -8) is world (33, -13), grass.
  truth.x_m = 25;
  truth.y_m = -25;
  truth.yaw_rad = M_PI / 2;
  ASSERT_EQ(f.process(0, ConstImageU8(), sup, 0, out, 16, &n, &st, nullptr), Status::kOk);
  EXPECT_EQ(argmax(out[0]), msg::kSuperObstacle);
  EXPECT_EQ(argmax(out[2]), msg::kSuperGround);
  for (int i = 0; i < n; ++i) {
    float sum = 0;
    for (float q : out[i].q) sum += q;
    EXPECT_FLOAT_EQ(sum, 1.0f);
  }
}

TEST(TruthFarField, DenseFillsTheClassifiersFanEveryMetre) {
  FixedPoints inner;
  sim::VehicleState truth;
  TruthFarField f;
  f.init(&inner, &world(), &truth, TruthFarFieldMode::kDense);
  stereo::StereoSupervisor sup;
  static map::EnergyPoint out[8192];
  int n = 0;
  ASSERT_EQ(f.process(0, ConstImageU8(), sup, 0, out, 8192, &n, nullptr, nullptr), Status::kOk);
  // The fan spans the points' bearings: -33.7 deg (12, -8) to +26.6 deg (10, 5), 1.05 rad.
  const float lo = std::atan2(-8.0f, 12.0f), hi = std::atan2(5.0f, 10.0f);
  int scrub = 0, expected_scrub = 0;
  float rmin = 1e9f, rmax = 0;
  for (int i = 0; i < n; ++i) {
    const float r = std::hypot(out[i].x_m, out[i].y_m), b = std::atan2(out[i].y_m, out[i].x_m);
    rmin = std::fmin(rmin, r);
    rmax = std::fmax(rmax, r);
    EXPECT_GE(b, lo - 1e-4f);
    EXPECT_LE(b, hi + 1e-4f);
    const bool in_scrub = out[i].x_m > 20.5f && out[i].x_m < 29.5f && std::fabs(out[i].y_m) < 4.5f;
    const bool near_scrub = out[i].x_m > 19.7f && out[i].x_m < 30.3f && std::fabs(out[i].y_m) < 5.3f;
    expected_scrub += in_scrub;
    if (in_scrub) {
      EXPECT_EQ(argmax(out[i]), msg::kSuperObstacle) << out[i].x_m << "," << out[i].y_m;
    }
    if (argmax(out[i]) == msg::kSuperObstacle) {
      ++scrub;
      // Off the scrub, an obstacle can only be the rock.
      if (!near_scrub) {
        EXPECT_LT(std::hypot(out[i].x_m - 10, out[i].y_m - 5), 1.5f) << out[i].x_m << "," << out[i].y_m;
      }
    }
  }
  EXPECT_NEAR(rmin, TruthFarField::kDenseNearM, 1e-3);
  EXPECT_GT(rmax, TruthFarField::kDenseFarM - 2.0f);
  EXPECT_LE(rmax, TruthFarField::kDenseFarM + 1e-3f);
  // About 1.05 rad x (16 rings a metre apart at 4-19 m + 31 two metres apart at 20-80 m).
  EXPECT_GT(n, 1500);
  EXPECT_LT(n, 3500);
  EXPECT_GE(expected_scrub, 30);  // 10 x 10 m of scrub, 4 rings 2 m apart of about 10 points
  EXPECT_GE(scrub, expected_scrub);
  // The cap holds.
  ASSERT_EQ(f.process(0, ConstImageU8(), sup, 0, out, 100, &n, nullptr, nullptr), Status::kOk);
  EXPECT_EQ(n, 100);
}

}  // namespace
}  // namespace lagr::app
