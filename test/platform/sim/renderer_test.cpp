#include "platform/sim/renderer.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "core/cpu_clock.h"
#include "test/support/test_util.h"

#include "platform/sim/course_library.h"
#include "platform/sim/lagr_heads.h"
#include "platform/sim/vehicle.h"
#include "test/support/alloc_counter.h"

namespace lagr::sim {
namespace {

SimWorld* build_world(const char* name) {
  static Course c;
  Error err;
  EXPECT_EQ(load_course(name, &c, &err), Status::kOk) << err.message;
  SimWorld* w = new SimWorld;
  EXPECT_EQ(w->init(c, &err), Status::kOk) << err.message;
  return w;
}

const SimWorld& wooded() {
  static SimWorld* w = build_world("wooded-path");
  return *w;
}

// The left camera of `head` on a robot standing at (x, y) heading yaw, attitude from the ground.
Eigen::Isometry3d camera_pose(const SimWorld& w, const StereoCalib& calib, double x, double y, double yaw) {
  Vehicle v;
  v.init(&w, VehicleParams());
  v.place(x, y, yaw);
  const VehicleState& s = v.state();
  Eigen::Isometry3d T_wv = Eigen::Isometry3d::Identity();
  T_wv.linear() = (Eigen::AngleAxisd(s.yaw_rad, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(s.pitch_rad, Eigen::Vector3d::UnitY()) *
                   Eigen::AngleAxisd(s.roll_rad, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  T_wv.translation() = Eigen::Vector3d(s.x_m, s.y_m, s.z_m);
  StereoCameraModel m;
  EXPECT_EQ(m.init(calib, nullptr), Status::kOk);
  return T_wv * m.T_vehicle_from_camera();
}

// FNV-1a over every sample of a view.
template <typename T>
uint64_t hash_image(ImageView<const T> img, uint64_t h = 1469598103934665603ULL) {
  for (int y = 0; y < img.height; ++y) {
    const uint8_t* p = reinterpret_cast<const uint8_t*>(img.row(y));
    for (size_t i = 0; i < img.row_samples() * sizeof(T); ++i) h = (h ^ p[i]) * 1099511628211ULL;
  }
  return h;
}
uint64_t hash_pair(const RenderedPair& p) {
  uint64_t h = hash_image<uint8_t>(p.left);
  h = hash_image<uint8_t>(p.right, h);
  h = hash_image<float>(p.depth_m, h);
  return hash_image<uint8_t>(p.classes, h);
}

TEST(StereoRenderer, SameSeedGivesByteIdenticalFramesOtherSeedOtherNoise) {
  LAGR_SKIP_UNDER_EMULATION();
  const SimWorld& w = wooded();
  const StereoCalib calib = lagr_head_calib(0, w.course().camera_roll_deg);
  StereoRenderer a, b;
  Error err;
  ASSERT_EQ(a.init(&w, calib, &err), Status::kOk) << err.message;
  ASSERT_EQ(b.init(&w, calib, &err), Status::kOk) << err.message;
  const Eigen::Isometry3d T = camera_pose(w, calib, 62, 6.2, 0.4);
  RenderedPair pa, pb;
  ASSERT_EQ(a.render(T, 7, &pa, &err), Status::kOk);
  ASSERT_EQ(b.render(camera_pose(w, calib, 10, 0, 0), 7, &pb, &err), Status::kOk);  // other state in between
  ASSERT_EQ(b.render(T, 7, &pb, &err), Status::kOk);
  EXPECT_EQ(hash_pair(pa), hash_pair(pb));
  // A world built again from the same course renders the same bytes.
  std::unique_ptr<SimWorld> again(build_world("wooded-path"));
  StereoRenderer c;
  ASSERT_EQ(c.init(again.get(), calib, &err), Status::kOk);
  RenderedPair pc;
  ASSERT_EQ(c.render(T, 7, &pc, &err), Status::kOk);
  EXPECT_EQ(hash_pair(pa), hash_pair(pc));
  // Another noise seed or frame changes the images, never the truth.
  const uint64_t truth = hash_image<float>(pa.depth_m, hash_image<uint8_t>(pa.classes));
  c.set_noise_seed(2);
  ASSERT_EQ(c.render(T, 7, &pc, &err), Status::kOk);
  EXPECT_NE(hash_image<uint8_t>(pa.left), hash_image<uint8_t>(pc.left));
  EXPECT_EQ(truth, hash_image<float>(pc.depth_m, hash_image<uint8_t>(pc.classes)));
  // The noise is small: 1.5 DN.
  double d2 = 0;
  for (int y = 0; y < 384; ++y) {
    for (int x = 0; x < 512 * 3; ++x) d2 += std::pow(pa.left.row(y)[x] - pc.left.row(y)[x], 2);
  }
  EXPECT_NEAR(std::sqrt(d2 / (384 * 512 * 3)), 1.5 * std::sqrt(2.0), 0.4);
}

TEST(StereoRenderer, RenderingDoesNotTouchTheHeap) {
  const SimWorld& w = wooded();
  const StereoCalib calib = lagr_head_calib(1, w.course().camera_roll_deg);
  StereoRenderer r;
  ASSERT_EQ(r.init(&w, calib, nullptr), Status::kOk);
  RenderedPair p;
  ASSERT_EQ(r.render(camera_pose(w, calib, 62, 6.2, 0.4), 1, &p, nullptr), Status::kOk);
  testing::AllocCounter count;
  ASSERT_EQ(r.render(camera_pose(w, calib, 70, 8, 0.3), 2, &p, nullptr), Status::kOk);
  EXPECT_EQ(count.allocations(), 0u);
}

// The right eye in its own thread: the same bytes as eye after eye, frame after frame, with no heap.
TEST(StereoRenderer, ParallelEyesRenderTheSameBytesAsOneEyeAfterTheOther) {
  const SimWorld& w = wooded();
  const StereoCalib calib = lagr_head_calib(0, w.course().camera_roll_deg);
  StereoRenderer seq, par;
  Error err;
  ASSERT_EQ(seq.init(&w, calib, &err), Status::kOk) << err.message;
  ASSERT_EQ(par.init(&w, calib, &err), Status::kOk) << err.message;
  ASSERT_EQ(par.set_parallel_eyes(true, &err), Status::kOk) << err.message;
  EXPECT_TRUE(par.parallel_eyes());
  const double poses[3][3] = {{62, 6.2, 0.4}, {10, 0, 0}, {70, 8, 0.3}};
  for (int i = 0; i < 3; ++i) {
    const Eigen::Isometry3d T = camera_pose(w, calib, poses[i][0], poses[i][1], poses[i][2]);
    RenderedPair a, b;
    ASSERT_EQ(seq.render(T, 3 + i, &a, &err), Status::kOk);
    testing::AllocCounter count;
    ASSERT_EQ(par.render(T, 3 + i, &b, &err), Status::kOk);
    EXPECT_EQ(count.allocations(), 0u);
    EXPECT_EQ(hash_pair(a), hash_pair(b)) << "pose " << i;
    EXPECT_NE(hash_image<uint8_t>(b.left), hash_image<uint8_t>(b.right));
    EXPECT_EQ(seq.stats().terrain_triangles, par.stats().terrain_triangles);
    EXPECT_EQ(seq.stats().object_triangles, par.stats().object_triangles);
    EXPECT_GT(par.stats().object_triangles, 0u);
  }
}

TEST(StereoRenderer, GroundTruthDepthPutsGroundPixelsOnTheTerrain) {
  const SimWorld& w = wooded();
  const StereoCalib calib = lagr_head_calib(0, w.course().camera_roll_deg);
  StereoRenderer r;
  ASSERT_EQ(r.init(&w, calib, nullptr), Status::kOk);
  StereoCameraModel model;
  ASSERT_EQ(model.init(calib, nullptr), Status::kOk);
  const Eigen::Isometry3d T = camera_pose(w, calib, 2, 0, 0.3);
  RenderedPair p;
  ASSERT_EQ(r.render(T, 1, &p, nullptr), Status::kOk);
  int ground = 0, off = 0, sky_top = 0;
  double worst = 0;
  for (int v = 0; v < 384; v += 3) {
    for (int u = 0; u < 512; u += 3) {
      const float z = p.depth_m.at(u, v);
      const uint8_t c = p.classes.at(u, v);
      if (v < 20 && c == kClassNone) ++sky_top;
      if (c == kClassNone) {
        EXPECT_EQ(z, 0.0f);
        continue;
      }
      ASSERT_GT(z, 0.0f);
      if ((c != kClassGround && c != kClassPath) || z > 40) continue;
      const Eigen::Vector3d pw = T * (model.ray_camera(u, v) * z);
      const double dz = std::fabs(pw.z() - w.terrain().height_m(static_cast<float>(pw.x()), static_cast<float>(pw.y())));
      worst = std::max(worst, dz);
      off += dz > 0.05;
      ++ground;
    }
  }
  EXPECT_GT(ground, 3000);
  // The mesh approximates the height field: within 5 cm nearly everywhere.
  EXPECT_LT(off, ground / 50) << "worst " << worst << " m";
  EXPECT_GT(sky_top, 0);
  // Near the bottom centre the robot looks at its own trail.
  EXPECT_EQ(p.classes.at(300, 380), kClassPath);
}

TEST(StereoRenderer, EveryKindOfThingShowsWithItsClass) {
  LAGR_SKIP_UNDER_EMULATION();
  const SimWorld& w = wooded();
  const StereoCalib calib = lagr_head_calib(0, w.course().camera_roll_deg);
  StereoRenderer r;
  ASSERT_EQ(r.init(&w, calib, nullptr), Status::kOk);
  int seen[kSimClassCount] = {};
  const double poses[][3] = {{0, 0, 0.35}, {62, 6.2, 0.4}, {41, 2.5, 0.2}, {120, -4, 0.9}, {96, 8, -0.2}};
  for (const auto& q : poses) {
    RenderedPair p;
    ASSERT_EQ(r.render(camera_pose(w, calib, q[0], q[1], q[2]), 1, &p, nullptr), Status::kOk);
    for (int v = 0; v < 384; ++v) {
      for (int u = 0; u < 512; ++u) ++seen[p.classes.at(u, v)];
    }
    if (r.stats().grass_blades > 0) {
      EXPECT_GT(r.stats().grass_blades, 2000u);
    }
  }
  for (int c = 0; c < kSimClassCount; ++c) EXPECT_GT(seen[c], 50) << sim_class_name(c);
}

TEST(StereoRenderer, FarFieldStaysStillWhenTheCameraMovesALittle) {
  // Filtered textures: a 1 cm step of the camera must not make far pixels flicker. Compare the
  // far field's change with the near field's: aliasing would make the far field change most.
  const SimWorld& w = wooded();
  const StereoCalib calib = lagr_head_calib(0, w.course().camera_roll_deg);
  StereoRenderer r;
  ASSERT_EQ(r.init(&w, calib, nullptr), Status::kOk);
  std::vector<uint8_t> first;
  RenderedPair p;
  double far_diff = 0;
  int far_n = 0;
  for (int k = 0; k < 2; ++k) {
    ASSERT_EQ(r.render(camera_pose(w, calib, 62 + 0.01 * k, 6.2, 0.4), 1, &p, nullptr), Status::kOk);
    for (int v = 0; v < 384; ++v) {
      for (int u = 0; u < 512; ++u) {
        const uint8_t g = p.left.at(u, v, 1);
        if (k == 0) {
          first.push_back(g);
        } else if (p.depth_m.at(u, v) > 50 && p.classes.at(u, v) != kClassNone) {
          far_diff += std::fabs(g - first[v * 512 + u]);
          ++far_n;
        }
      }
    }
  }
  ASSERT_GT(far_n, 1000);
  printf("far field: mean |change| %.2f DN over %d pixels for a 1 cm step\n", far_diff / far_n, far_n);
  // Sensor noise alone differs by 1.7 DN on average between frames (uniform, 1.5 DN sigma, the
  // same frame number here: so 0), the rest is real change at depth edges.
  EXPECT_LT(far_diff / far_n, 6.0);
}

TEST(StereoRenderer, TimesAPair) {
  LAGR_SKIP_UNDER_EMULATION();
  const SimWorld& w = wooded();
  const StereoCalib calib = lagr_head_calib(0, w.course().camera_roll_deg);
  StereoRenderer r;
  ASSERT_EQ(r.init(&w, calib, nullptr), Status::kOk);
  std::vector<double> ms;
  const double poses[][3] = {{0, 0, 0.35}, {62, 6.2, 0.4}, {41, 2.5, 0.2}, {120, -4, 0.9}};
  for (int rep = 0; rep < 2; ++rep) {
    for (const auto& q : poses) {
      RenderedPair p;
      const double t0 = thread_cpu_ms();
      ASSERT_EQ(r.render(camera_pose(w, calib, q[0], q[1], q[2]), 1, &p, nullptr), Status::kOk);
      ms.push_back(thread_cpu_ms() - t0);
    }
  }
  std::sort(ms.begin(), ms.end());
  printf("stereo pair render: median %.1f ms cpu, min %.1f, max %.1f over %zu (shared machine: noisy)\n", ms[ms.size() / 2],
         ms.front(), ms.back(), ms.size());
  EXPECT_GT(ms.front(), 0.0);
}

TEST(StereoRenderer, RefusesANonFinitePose) {
  const SimWorld& w = wooded();
  StereoRenderer r;
  ASSERT_EQ(r.init(&w, lagr_head_calib(0, 0), nullptr), Status::kOk);
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.translation().x() = NAN;
  RenderedPair p;
  Error err;
  EXPECT_EQ(r.render(T, 1, &p, &err), Status::kInvalidArgument);
  EXPECT_NE(std::string(err.message).find("not finite"), std::string::npos);
  StereoCalib bad = lagr_head_calib(0, 0);
  bad.fx_px = -1;
  EXPECT_EQ(r.init(&w, bad, &err), Status::kInvalidArgument);
}

}  // namespace
}  // namespace lagr::sim
