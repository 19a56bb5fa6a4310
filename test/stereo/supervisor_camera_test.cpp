// One stereo supervisor taking turns between two heads (StereoSupervisor::set_camera): after a
// frame of one head, a frame of the other gives exactly what a supervisor of its own gives.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <vector>

#include "stereo/stereo_matcher.h"
#include "stereo/stereo_supervisor.h"
#include "test/stereo/ray_scene.h"
#include "test/support/alloc_counter.h"

namespace lagr::stereo {
namespace {

constexpr double kDeg = M_PI / 180.0;

// The two LAGR heads: 20 deg to either side, rolled differently.
StereoCalib head_calib(int head) {
  StereoCalib c = testing::lagr_like_calib();
  c.yaw_rad = (head == 0 ? 20.0 : -20.0) * kDeg;
  c.roll_rad = (head == 0 ? 1.5 : -2.0) * kDeg;
  return c;
}

testing::RayScene scene() {
  testing::RayScene s;
  for (int side = -1; side <= 1; side += 2) {
    s.boxes.push_back({5.0f, 5.6f, side * 2.2f - 0.7f, side * 2.2f + 0.7f, 0.0f, 1.2f, testing::kTruthObstacle});
    s.boxes.push_back({8.0f, 8.4f, side * 4.0f - 0.2f, side * 4.0f + 0.2f, 0.0f, 2.5f, testing::kTruthObstacle});
  }
  return s;
}

// One head's rendered pair through the matcher.
struct HeadFrame {
  ImagePool pool;
  ImageU16 disp;
  explicit HeadFrame(const StereoCalib& calib) {
    Error err;
    StereoCameraModel model;
    EXPECT_EQ(model.init(calib, &err), Status::kOk) << err.message;
    const testing::SceneFrame f = testing::render_scene(scene(), model, 5);
    ImageU8 left, right;
    EXPECT_EQ(pool.init(2 << 20, &err), Status::kOk);
    EXPECT_EQ(pool.alloc(f.width, f.height, 1, &left, &err), Status::kOk);
    EXPECT_EQ(pool.alloc(f.width, f.height, 1, &right, &err), Status::kOk);
    EXPECT_EQ(pool.alloc(f.width, f.height, 1, &disp, &err), Status::kOk);
    for (int v = 0; v < f.height; ++v) {
      for (int u = 0; u < f.width; ++u) {
        left.at(u, v) = f.left[v * f.width + u];
        right.at(u, v) = f.right[v * f.width + u];
      }
    }
    StereoMatcher matcher;
    EXPECT_EQ(matcher.init(f.width, f.height, 64, StereoParams(), &err), Status::kOk) << err.message;
    EXPECT_EQ(matcher.compute(left, right, disp, nullptr, &err), Status::kOk) << err.message;
  }
};

struct Labels {
  SupervisorFrame frame;
  std::vector<WindowLabel> labels;
};

Labels run(StereoSupervisor& sup, const HeadFrame& f) {
  Error err;
  Labels out;
  EXPECT_EQ(sup.process_disparity(f.disp, 1000, &err), Status::kOk) << err.message;
  out.frame = sup.frame();
  std::vector<WindowRect> rects(2048);
  rects.resize(tile_windows(f.disp.width, f.disp.height, 25, 12, rects.data(), 2048));
  out.labels.resize(rects.size());
  EXPECT_EQ(sup.label_windows(rects.data(), static_cast<int>(rects.size()), 1.0f, out.labels.data(), &err),
            Status::kOk)
      << err.message;
  return out;
}

void expect_same(const Labels& a, const Labels& b) {
  EXPECT_EQ(a.frame.verdict, b.frame.verdict);
  EXPECT_EQ(a.frame.points, b.frame.points);
  ASSERT_EQ(a.frame.plane_count, b.frame.plane_count);
  for (int i = 0; i < a.frame.plane_count; ++i) {
    EXPECT_EQ(a.frame.planes[i].offset_m, b.frame.planes[i].offset_m);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(a.frame.planes[i].normal[k], b.frame.planes[i].normal[k]);
  }
  ASSERT_EQ(a.labels.size(), b.labels.size());
  int differ = 0, labelled = 0;
  for (size_t i = 0; i < a.labels.size(); ++i) {
    labelled += a.labels[i].label != msg::kUnlabelled;
    differ += std::memcmp(&a.labels[i], &b.labels[i], sizeof(WindowLabel)) != 0;
  }
  EXPECT_EQ(differ, 0) << "of " << a.labels.size() << " windows";
  EXPECT_GT(labelled, 50);
}

TEST(SupervisorCamera, TakingTurnsBetweenHeadsGivesEachHeadsOwnLabels) {
  const HeadFrame f0(head_calib(0)), f1(head_calib(1));
  Error err;
  StereoSupervisor own0, own1, shared;
  ASSERT_EQ(own0.init(head_calib(0), SupervisorParams(), &err), Status::kOk) << err.message;
  ASSERT_EQ(own1.init(head_calib(1), SupervisorParams(), &err), Status::kOk) << err.message;
  ASSERT_EQ(shared.init(head_calib(0), SupervisorParams(), &err), Status::kOk) << err.message;
  const Labels want0 = run(own0, f0), want1 = run(own1, f1);
  // The heads see the scene differently: the test would not tell a stale camera otherwise.
  int differ = 0;
  for (size_t i = 0; i < want0.labels.size(); ++i) differ += want0.labels[i].label != want1.labels[i].label;
  ASSERT_GT(differ, 20);

  for (int round = 0; round < 2; ++round) {
    expect_same(run(shared, f0), want0);
    {
      testing::AllocCounter count;
      ASSERT_EQ(shared.set_camera(head_calib(1), &err), Status::kOk) << err.message;
      EXPECT_EQ(count.allocations(), 0u);
    }
    EXPECT_EQ(shared.frame().verdict, SupervisorVerdict::kNotProcessed) << "the other head's frame outlived the switch";
    expect_same(run(shared, f1), want1);
    ASSERT_EQ(shared.set_camera(head_calib(0), &err), Status::kOk) << err.message;
  }
}

TEST(SupervisorCamera, RefusesAnotherImageSizeOrABadCalibration) {
  Error err;
  StereoSupervisor sup;
  EXPECT_EQ(sup.set_camera(head_calib(0), &err), Status::kInvalidArgument);  // not initialised
  ASSERT_EQ(sup.init(head_calib(0), SupervisorParams(), &err), Status::kOk) << err.message;
  StereoCalib wide = head_calib(1);
  wide.width_px = 640;
  wide.cx_px = 319.5;
  EXPECT_EQ(sup.set_camera(wide, &err), Status::kInvalidArgument);
  EXPECT_NE(std::strstr(err.message, "640x384"), nullptr) << err.message;
  StereoCalib bad = head_calib(1);
  bad.baseline_m = -0.1;
  EXPECT_EQ(sup.set_camera(bad, &err), Status::kInvalidArgument);
  // A refusal leaves the camera it had.
  EXPECT_EQ(sup.model().calib().yaw_rad, head_calib(0).yaw_rad);
}

}  // namespace
}  // namespace lagr::stereo
