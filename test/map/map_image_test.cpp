#include "map/map_image.h"

#include <cstring>
#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "io/image_file.h"
#include "test/support/test_util.h"

namespace lagr::map {
namespace {

struct Fixture {
  std::unique_ptr<PolarMap> map = std::make_unique<PolarMap>();
  ImagePool pool;
  Fixture() {
    PolarGeometry g;
    Error err;
    EXPECT_EQ(make_polar_geometry(PolarGeometryParams{}, &g, &err), Status::kOk);
    EXPECT_EQ(map->init(g, PolarMapParams{}, &err), Status::kOk);
    EXPECT_EQ(pool.init(4 << 20, &err), Status::kOk);
    // A wall of super-obstacle 10 m north, ground everywhere east.
    std::vector<EnergyPoint> pts;
    for (float x = -5; x <= 5; x += 0.1f) {
      EnergyPoint p;
      p.x_m = 10;  // the robot faces north: vehicle x is north
      p.y_m = -x;
      p.q[kSuperObstacle] = 1;
      pts.push_back(p);
    }
    for (float y = 1; y < 20; y += 0.2f) {
      EnergyPoint p;
      p.x_m = 0;
      p.y_m = -y;  // to the right of a north-facing robot: east
      p.q[kGround] = 1;
      pts.push_back(p);
    }
    msg::Pose2D pose;
    pose.yaw_rad = M_PI / 2;
    EXPECT_EQ(map->insert_energies(pose, 1000, pts.data(), static_cast<int>(pts.size()), nullptr, &err), Status::kOk);
  }
};

bool same(const uint8_t* p, Rgb c) { return p[0] == c.r && p[1] == c.g && p[2] == c.b; }

TEST(MapImage, CartesianIsNorthUpWithTheContentWhereItIs) {
  Fixture f;
  ImageU8 img;
  Error err;
  ASSERT_EQ(f.pool.alloc(200, 200, 3, &img, &err), Status::kOk);
  ASSERT_EQ(render_cartesian(*f.map, 1000, 0.2, img, &err), Status::kOk) << err.message;  // 40 m square
  // 10.1 m north of the centre: 51 pixels above it (pixel centres are at half pixels).
  EXPECT_TRUE(same(&img.at(100, 100 - 51), cost_colour(kCostLethal)));
  EXPECT_TRUE(same(&img.at(100 + 50, 99), cost_colour(8)));  // 10.1 m east, 0.1 m north: ground
  EXPECT_TRUE(same(&img.at(100 - 50, 100 + 50), cost_colour(kCostUnknown)));
  EXPECT_TRUE(same(&img.at(100, 100), Rgb{255, 255, 255}));  // the centre cross
  ImageU8 wide;
  ASSERT_EQ(f.pool.alloc(100, 100, 3, &wide, &err), Status::kOk);
  ASSERT_EQ(render_cartesian(*f.map, 1000, 5.0, wide, &err), Status::kOk);  // 500 m: corners off the map
  EXPECT_TRUE(same(&wide.at(0, 0), Rgb{0, 0, 0}));
  EXPECT_EQ(render_cartesian(*f.map, 1000, 0, wide, &err), Status::kInvalidArgument);
}

TEST(MapImage, PolarHasOneBlockPerCellAndRoundTripsThroughPng) {
  Fixture f;
  const int bins = f.map->bins(), rings = f.map->rings();
  ImageU8 img;
  Error err;
  ASSERT_EQ(f.pool.alloc(bins * 2, rings * 3, 3, &img, &err), Status::kOk);
  ASSERT_EQ(render_polar(*f.map, 1000, img, &err), Status::kOk) << err.message;
  // North = bin 45, ring 40 (10 m) is lethal; drawn with the outer ring at the top.
  const int row = (rings - 1 - 40) * 3 + 1;
  EXPECT_TRUE(same(&img.at(45 * 2, row), cost_colour(kCostLethal)));
  EXPECT_TRUE(same(&img.at(135 * 2, row), cost_colour(kCostUnknown)));
  ImageU8 odd;
  ASSERT_EQ(f.pool.alloc(bins + 1, rings, 3, &odd, &err), Status::kOk);
  EXPECT_EQ(render_polar(*f.map, 1000, odd, &err), Status::kInvalidArgument);

  const std::string path = lagr::testing::scratch_dir("map_image") + "/polar.png";
  ASSERT_EQ(io::write_png(path.c_str(), img, &err), Status::kOk) << err.message;
  ImageU8 back;
  ASSERT_EQ(io::read_image(path.c_str(), f.pool, &back, &err), Status::kOk) << err.message;
  ASSERT_EQ(back.width, img.width);
  ASSERT_EQ(back.height, img.height);
  ASSERT_EQ(back.channels, 3);
  for (int y = 0; y < img.height; ++y) {
    ASSERT_EQ(memcmp(back.row(y), img.row(y), static_cast<size_t>(img.width) * 3), 0) << "row " << y;
  }
  EXPECT_EQ(io::write_png("/nonexistent-dir/x.png", img, &err), Status::kIoError);
  EXPECT_NE(strstr(err.message, "/nonexistent-dir/x.png"), nullptr);
}

TEST(MapImage, CostColoursRunGreenToRed) {
  EXPECT_EQ(cost_colour(1).g, 200);
  EXPECT_EQ(cost_colour(1).r, 0);
  EXPECT_EQ(cost_colour(254).r, 220);
  EXPECT_EQ(cost_colour(254).g, 0);
  EXPECT_GT(cost_colour(128).r, 200);
  EXPECT_GT(cost_colour(128).g, 200);
}

}  // namespace
}  // namespace lagr::map
