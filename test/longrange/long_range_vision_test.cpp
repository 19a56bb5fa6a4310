// Eigen asserts on any heap use in this file's instantiations while malloc is disallowed.
#define EIGEN_RUNTIME_NO_MALLOC
#include "longrange/long_range_vision.h"

#include <cmath>
#include <cstring>
#include <vector>

#include <gtest/gtest.h>

#include "core/rng.h"
#include "test/longrange/lr_test_util.h"
#include "test/support/alloc_counter.h"
#include "test/support/test_util.h"

namespace lagr::longrange {
namespace {

using testing::lagr_calib;
using testing::render_ground;

// A ground of two materials, by the side of the vehicle's centre line: fine grey gravel on the
// left (y > 0), coarse green-and-brown scrub on the right. Textures are world-fixed, so the same
// material looks alike near and far once the pyramid has rescaled it.
void paint(double x, double y, uint8_t* px) {
  const uint32_t cx = static_cast<uint32_t>(std::floor(x * 8) + 100000), cy = static_cast<uint32_t>(std::floor(y * 8) + 100000);
  const uint32_t h = (cx * 73856093u) ^ (cy * 19349663u);
  const int n = static_cast<int>((h >> 8) % 60);
  if (y > 0) {
    px[0] = px[1] = static_cast<uint8_t>(130 + n), px[2] = static_cast<uint8_t>(125 + n);
  } else {
    const bool brown = (h >> 3) & 1;
    px[0] = static_cast<uint8_t>(brown ? 110 + n : 40 + n / 2);
    px[1] = static_cast<uint8_t>(brown ? 80 + n / 2 : 120 + n);
    px[2] = static_cast<uint8_t>(30 + n / 3);
  }
}

struct Scene {
  StereoCalib calib = lagr_calib(1.3);
  StereoCameraModel model;
  ImagePool pool;
  ImageU8 rgb;
  features::DbnWeights weights;
  Scene() {
    EXPECT_EQ(model.init(calib, nullptr), Status::kOk);
    EXPECT_EQ(pool.init(48u << 20, nullptr), Status::kOk);
    EXPECT_EQ(pool.alloc(512, 384, 3, &rgb, nullptr), Status::kOk);
    const uint8_t sky[3] = {150, 180, 230};
    render_ground(model, rgb, paint, sky);
    features::random_dbn_weights(3, &weights);
  }
};

LongRangeParams test_params() {
  LongRangeParams p;
  p.classifier.ring_capacity = 2000;
  p.classifier.steps_per_frame = 400;
  p.classifier.learning_rate = 0.02f;
  return p;
}

// Supervision only within `max_range_m`: left material super-ground, right material obstacle.
void near_labels(const LongRangeVision& v, double max_range_m, std::vector<WindowLabel>* labels) {
  labels->assign(v.window_count(), WindowLabel());
  for (int w = 0; w < v.window_count(); ++w) {
    const PyramidWindow& win = v.windows()[w];
    if (!win.on_ground || win.range_m > max_range_m || std::fabs(win.y_m) < 1.0) continue;
    (*labels)[w].label = win.y_m > 0 ? msg::kSuperGround : msg::kObstacle;
    (*labels)[w].confidence = 1;
  }
}

TEST(LongRangeVision, LearnsNearAndClassifiesFar) {
  Scene s;
  LongRangeVision v;
  Error err;
  ASSERT_EQ(v.init(s.calib, test_params(), s.weights, &s.pool, &err), Status::kOk) << err.message;
  ASSERT_EQ(v.set_ground_from_calib(&err), Status::kOk) << err.message;
  std::vector<WindowLabel> labels;
  near_labels(v, 12.0, &labels);
  LongRangeFrame f;
  for (int frame = 0; frame < 5; ++frame) {
    ASSERT_EQ(v.process(s.rgb, labels.data(), 1000000ull * frame, &f, &err), Status::kOk) << err.message;
  }
  EXPECT_EQ(f.windows, v.window_count());
  EXPECT_GE(f.labelled, 8);
  EXPECT_EQ(f.trained, f.labelled);
  EXPECT_GT(f.classified, 200);
  // Beyond the supervised range, the side of the line decides the class.
  int right = 0, total = 0;
  for (int w = 0; w < f.windows; ++w) {
    const PyramidWindow& win = v.windows()[w];
    if (!f.out[w].classified || win.range_m <= 15 || win.range_m > 60 || std::fabs(win.bearing_rad) < 0.1) continue;
    const bool traversable = msg::terrain_traversable(f.out[w].predicted);
    right += traversable == (win.y_m > 0);
    ++total;
    float sum = 0;
    for (float q : f.out[w].q) sum += q;
    EXPECT_NEAR(sum, 1.0f, 1e-4f);
  }
  ASSERT_GT(total, 50);
  printf("far windows right: %d of %d\n", right, total);
  EXPECT_GT(static_cast<double>(right) / total, 0.9) << right << " of " << total;
  // The map batch: every classified window, its ground point and q.
  std::vector<map::EnergyPoint> pts(f.windows);
  const int n = to_energy_points(f, v.windows(), pts.data(), static_cast<int>(pts.size()));
  EXPECT_EQ(n, f.classified);
  EXPECT_EQ(to_energy_points(f, v.windows(), pts.data(), 3), 3);
}

// Two heads, one classifier: what the left head's labels teach, the right head (never given a
// label) classifies with; with a classifier of its own it would know nothing.
TEST(LongRangeVision, HeadsSharingAClassifierLearnFromEachOther) {
  Scene s;
  const StereoCalib right_calib = lagr_calib(1.3, 15, 0, -20);
  StereoCameraModel right_model;
  ASSERT_EQ(right_model.init(right_calib, nullptr), Status::kOk);
  ImageU8 right_rgb;
  ASSERT_EQ(s.pool.alloc(512, 384, 3, &right_rgb, nullptr), Status::kOk);
  const uint8_t sky[3] = {150, 180, 230};
  render_ground(right_model, right_rgb, paint, sky);
  for (const bool shared : {false, true}) {
    LongRangeVision left, right;
    Error err;
    ASSERT_EQ(left.init(s.calib, test_params(), s.weights, &s.pool, &err), Status::kOk) << err.message;
    ASSERT_EQ(right.init(right_calib, test_params(), s.weights, &s.pool, &err, &left, shared ? &left : nullptr),
              Status::kOk)
        << err.message;
    ASSERT_EQ(left.set_ground_from_calib(&err), Status::kOk);
    ASSERT_EQ(right.set_ground_from_calib(&err), Status::kOk);
    EXPECT_EQ(&right.classifier() == &left.classifier(), shared);
    std::vector<WindowLabel> labels;
    near_labels(left, 12.0, &labels);
    LongRangeFrame f;
    for (int frame = 0; frame < 5; ++frame) {
      ASSERT_EQ(left.process(s.rgb, labels.data(), 1000000ull * frame, &f, &err), Status::kOk) << err.message;
      ASSERT_EQ(right.process(right_rgb, nullptr, 1000000ull * frame + 500000, &f, &err), Status::kOk) << err.message;
    }
    EXPECT_EQ(right.classifier().samples() > 0, shared);
    int correct = 0, total = 0;
    for (int w = 0; w < f.windows; ++w) {
      const PyramidWindow& win = right.windows()[w];
      if (!f.out[w].classified || win.range_m <= 15 || win.range_m > 60 || std::fabs(win.y_m) < 2.0) continue;
      correct += msg::terrain_traversable(f.out[w].predicted) == (win.y_m > 0);
      ++total;
    }
    ASSERT_GT(total, 50);
    printf("right head, %s classifier: %d of %d far windows right\n", shared ? "shared" : "own", correct, total);
    if (shared) {
      EXPECT_GT(static_cast<double>(correct) / total, 0.9);
    } else {
      EXPECT_LT(static_cast<double>(correct) / total, 0.8);
    }
  }
}

TEST(LongRangeVision, ProcessAllocatesNothing) {
  Scene s;
  LongRangeVision v;
  ASSERT_EQ(v.init(s.calib, test_params(), s.weights, &s.pool, nullptr), Status::kOk);
  ASSERT_EQ(v.set_ground_from_calib(nullptr), Status::kOk);
  std::vector<WindowLabel> labels;
  near_labels(v, 12.0, &labels);
  LongRangeFrame f;
  ASSERT_EQ(v.process(s.rgb, labels.data(), 0, &f, nullptr), Status::kOk);
  ::lagr::testing::AllocCounter count;
  Eigen::internal::set_is_malloc_allowed(false);
  for (int i = 1; i < 4; ++i) {
    Error err;
    ASSERT_EQ(v.set_ground(Eigen::Vector3d(0, std::sin(0.01 * i), std::cos(0.01 * i)), 0.0, &err), Status::kOk);
    ASSERT_EQ(v.process(s.rgb, labels.data(), 100000ull * i, &f, &err), Status::kOk);
  }
  Eigen::internal::set_is_malloc_allowed(true);
  EXPECT_EQ(count.allocations(), 0u);
}

TEST(LongRangeVision, SameSeedSameOutput) {
  std::vector<float> q[2];
  for (int run = 0; run < 2; ++run) {
    Scene s;
    LongRangeVision v;
    ASSERT_EQ(v.init(s.calib, test_params(), s.weights, &s.pool, nullptr), Status::kOk);
    ASSERT_EQ(v.set_ground_from_calib(nullptr), Status::kOk);
    std::vector<WindowLabel> labels;
    near_labels(v, 12.0, &labels);
    LongRangeFrame f;
    ASSERT_EQ(v.process(s.rgb, labels.data(), 0, &f, nullptr), Status::kOk);
    for (int w = 0; w < f.windows; ++w) q[run].insert(q[run].end(), f.out[w].q, f.out[w].q + 5);
  }
  EXPECT_EQ(q[0], q[1]);
}

TEST(LongRangeVision, RefusesBadInput) {
  Scene s;
  LongRangeVision v;
  Error err;
  LongRangeFrame f;
  EXPECT_EQ(v.process(s.rgb, nullptr, 0, &f, &err), Status::kInvalidArgument);
  ASSERT_EQ(v.init(s.calib, test_params(), s.weights, &s.pool, &err), Status::kOk);
  EXPECT_EQ(v.process(s.rgb, nullptr, 0, &f, &err), Status::kInvalidArgument);
  EXPECT_NE(std::string(err.message).find("no ground"), std::string::npos) << err.message;
  ASSERT_EQ(v.set_ground_from_calib(&err), Status::kOk);
  EXPECT_EQ(v.set_ground(Eigen::Vector3d(0, 0, 1), 5.0, &err), Status::kInvalidArgument);  // camera under it
  EXPECT_EQ(v.process(s.rgb.crop(0, 0, 256, 384), nullptr, 0, &f, &err), Status::kInvalidArgument);
  // The earlier ground still holds, and a frame without labels classifies without training.
  ASSERT_EQ(v.process(s.rgb, nullptr, 0, &f, &err), Status::kOk) << err.message;
  EXPECT_EQ(f.labelled, 0);
  EXPECT_EQ(v.classifier().samples(), 0);
  LongRangeParams bad = test_params();
  bad.min_coverage = 2;
  LongRangeVision v2;
  EXPECT_EQ(v2.init(s.calib, bad, s.weights, &s.pool, &err), Status::kInvalidArgument);
}

}  // namespace
}  // namespace lagr::longrange
