// The reference path read in the planner's view: a straight path and a bent one over constructed
// views (lethal beyond a distance, unknown in a strip, off the map past a radius), every figure
// checked against what the view says.
#include "app/path_in_map.h"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>

#include <gtest/gtest.h>

namespace lagr::app {
namespace {

// A view in the local frame: lethal where x >= wall_x (within a metre of y = wall_y), unknown
// where 30 <= x < 35, off the map beyond off_r of the local origin, factor 2 elsewhere.
struct View {
  double wall_x = 1e9, wall_y = 0, off_r = 1e9;
};

PathSampleView read(const void* ctx, double x, double y) {
  const View& v = *static_cast<const View*>(ctx);
  PathSampleView s;
  s.on_map = std::hypot(x, y) < v.off_r;
  s.lethal = x >= v.wall_x && std::fabs(y - v.wall_y) < 1.0;
  s.unknown = !s.lethal && x >= 30 && x < 35;
  s.factor = s.lethal ? 0.0f : (s.unknown ? 5.0f : 2.0f);
  return s;
}

TEST(PathInMap, AStraightPathCountsEverySampleByRangeAndFindsTheFirstWall) {
  static const sim::Point2f line[] = {{0, 0}, {200, 0}};
  static PathInMap p;
  p.init(line, 2);
  View v;
  v.wall_x = 45;  // world 55 with the shift below
  // The robot at world (10, 0.5): nearest path point 10 m along; the local frame is 10 m behind.
  p.add_frame(10, 0.5, 10, 0, read, &v);
  ASSERT_EQ(p.frames(), 1);
  // Samples at world 11..90 m: ranges 1..80 (the one at 80 m itself is past the last band).
  EXPECT_EQ(p.band(0).samples, 11);  // ranges 1..11
  EXPECT_EQ(p.band(1).samples, 8);   // 12..19
  EXPECT_EQ(p.band(2).samples, 20);  // 20..39
  EXPECT_EQ(p.band(3).samples, 40);  // 40..79
  EXPECT_EQ(p.band(0).lethal + p.band(1).lethal + p.band(2).lethal, 0);
  EXPECT_EQ(p.band(3).lethal, 35);   // world 55..89 (local 45..79)
  EXPECT_EQ(p.band(3).unknown, 0);
  EXPECT_EQ(p.band(2).unknown, 5);   // local 30..34 = world 40..44 = ranges 30..34
  EXPECT_DOUBLE_EQ(p.band(2).factor_sum, 15 * 2.0 + 5 * 5.0);
  EXPECT_DOUBLE_EQ(p.last_open_along_m(), 45.0);  // world 55, 45 m along from the robot's 10
  EXPECT_DOUBLE_EQ(p.median_open_along_m(), 45.0);
  // The summary's figures are these: shares of the band's samples, the factor over the open ones.
  char* text = nullptr;
  size_t size = 0;
  FILE* f = open_memstream(&text, &size);
  ASSERT_NE(f, nullptr);
  p.write_json(f);
  fclose(f);
  const std::string json(text, size);
  free(text);
  EXPECT_NE(json.find("\"frames\": 1, \"open_along_m_median\": 45.0"), std::string::npos) << json;
  EXPECT_NE(json.find("\"20_40\": {\"samples\": 20, \"lethal\": 0.0000, \"unknown\": 0.2500, \"mean_factor\": 2.750}"),
            std::string::npos) << json;
  EXPECT_NE(json.find("\"40_80\": {\"samples\": 40, \"lethal\": 0.8750, \"unknown\": 0.0000, \"mean_factor\": 2.000}"),
            std::string::npos) << json;
}

TEST(PathInMap, ABentPathIsWalkedAlongItAndOffMapSamplesAreSkipped) {
  // East 20 m, then north: the samples past the corner are 20 m east, ranges grow slowly.
  static const sim::Point2f bent[] = {{0, 0}, {20, 0}, {20, 100}};
  static PathInMap p;
  p.init(bent, 3);
  View v;
  v.off_r = 50;  // local = world here (no shift)
  p.add_frame(0, 0, 0, 0, read, &v);
  long total = 0;
  for (int b = 0; b < kPathBands; ++b) total += p.band(b).samples;
  // Along 1..80: 1..20 east, then (20, 1..60) north: on the map while hypot(20, y) < 50, y <= 45.
  EXPECT_EQ(total, 20 + 45);
  EXPECT_DOUBLE_EQ(p.last_open_along_m(), 80.0) << "no wall: open to the end";
  // A wall across the north leg at y = 10 (x >= 19, |y - 10| < 1): first met at (20, 10), 30 m along.
  v.wall_x = 19;
  v.wall_y = 10;
  p.add_frame(0, 0, 0, 0, read, &v);
  EXPECT_DOUBLE_EQ(p.last_open_along_m(), 30.0);
  p.add_frame(0, 0, 0, 0, read, &v);
  EXPECT_EQ(p.frames(), 3);
  EXPECT_DOUBLE_EQ(p.median_open_along_m(), 30.0);  // of 80, 30, 30
}

}  // namespace
}  // namespace lagr::app
