// The project's stereo matcher on rendered pairs, scored against the rendered depth: the textures
// must give a matcher something to match on the ground, and what the brief says about scrub and
// tall grass must hold for a real matcher, not just by construction.
#include <cmath>
#include <cstdio>
#include <memory>

#include <gtest/gtest.h>

#include "test/support/test_util.h"

#include "platform/sim/course_library.h"
#include "platform/sim/geometry2d.h"
#include "platform/sim/lagr_heads.h"
#include "platform/sim/renderer.h"
#include "platform/sim/vehicle.h"
#include "stereo/stereo_matcher.h"

namespace lagr::sim {
namespace {

// Depth bands for scrub (m, along the optical axis): near (the short-range loop must still see
// it), middle, far (where real brush defeats stereo).
constexpr float kScrubBandsM[4] = {0.0f, 3.0f, 6.0f, 15.0f};

struct Tally {
  long ground = 0, ground_matched = 0, ground_bad3 = 0, ground_bad1 = 0;
  long scrub = 0, scrub_matched = 0, scrub_bad1 = 0;  // 4-15 m, as first measured
  // Scrub by depth band (kScrubBandsM): pixels, matched, matched within 1 px.
  long band_px[3] = {}, band_matched[3] = {}, band_good1[3] = {};
  long grass_matched = 0, grass_high = 0;
  double worst_frame_bad3 = 0;
  int frames = 0;
};

void score_course(const char* name, Tally* t) {
  static Course c;
  Error err;
  ASSERT_EQ(load_course(name, &c, &err), Status::kOk) << err.message;
  std::unique_ptr<SimWorld> w(new SimWorld);
  ASSERT_EQ(w->init(c, &err), Status::kOk);
  stereo::StereoMatcher matcher;
  ASSERT_EQ(matcher.init(512, 384, 64, stereo::StereoParams(), &err), Status::kOk) << err.message;
  ImagePool pool;
  ASSERT_EQ(pool.init(1 << 20, &err), Status::kOk);
  ImageU16 disp;
  ASSERT_EQ(pool.alloc(512, 384, 1, &disp, &err), Status::kOk);
  for (int head = 0; head < 2; ++head) {
    const StereoCalib calib = lagr_head_calib(head, c.camera_roll_deg);
    std::unique_ptr<StereoRenderer> r(new StereoRenderer);
    ASSERT_EQ(r->init(w.get(), calib, &err), Status::kOk);
    StereoCameraModel model;
    ASSERT_EQ(model.init(calib, &err), Status::kOk);
    const double fb = calib.fx_px * calib.baseline_m;
    const CourseShape& ref = c.reference_shape();
    for (float s = 5; s < polyline_length_m(c.shape_points(ref), ref.point_count) - 5; s += 25) {
      float x, y, tx, ty;
      point_at_arc(c.shape_points(ref), ref.point_count, s, &x, &y, &tx, &ty);
      Vehicle v;
      v.init(w.get(), VehicleParams());
      v.place(x, y, std::atan2(ty, tx));
      const VehicleState& vs = v.state();
      Eigen::Isometry3d T_wv = Eigen::Isometry3d::Identity();
      T_wv.linear() = (Eigen::AngleAxisd(vs.yaw_rad, Eigen::Vector3d::UnitZ()) *
                       Eigen::AngleAxisd(vs.pitch_rad, Eigen::Vector3d::UnitY()) * Eigen::AngleAxisd(vs.roll_rad, Eigen::Vector3d::UnitX()))
                          .toRotationMatrix();
      T_wv.translation() = Eigen::Vector3d(vs.x_m, vs.y_m, vs.z_m);
      RenderedPair pair;
      ASSERT_EQ(r->render(T_wv * model.T_vehicle_from_camera(), 1, &pair, &err), Status::kOk);
      matcher.compute(pair.left, pair.right, disp, nullptr, &err);
      long g = 0, gm = 0, gb3 = 0;
      for (int vv = 0; vv < 384; ++vv) {
        for (int u = 64; u < 512; ++u) {  // the matcher cannot see the first 64 columns' matches
          const uint8_t cl = pair.classes.at(u, vv);
          const float z = pair.depth_m.at(u, vv);
          if (z <= 0) continue;
          const uint16_t dq = disp.at(u, vv);
          const double err_px = dq ? std::fabs(dq / 256.0 - fb / z) : 0;
          if ((cl == kClassGround || cl == kClassPath) && z <= 12) {
            ++g;
            if (dq) {
              ++gm;
              gb3 += err_px > 3;
              t->ground_bad1 += err_px > 1;
            }
          } else if (cl == kClassScrub && z < kScrubBandsM[3]) {
            int b = 0;
            while (z >= kScrubBandsM[b + 1]) ++b;
            ++t->band_px[b];
            if (dq) {
              ++t->band_matched[b];
              t->band_good1[b] += err_px <= 1;
            }
            if (z > 4) {
              ++t->scrub;
              if (dq) {
                ++t->scrub_matched;
                t->scrub_bad1 += err_px > 1;
              }
            }
          } else if (cl == kClassTallGrass && z < 10 && dq) {
            Eigen::Vector3d pv;
            if (model.vehicle_point_from_disparity(u, vv, dq / 256.0, &pv)) {
              const Eigen::Vector3d pw = T_wv * pv;
              ++t->grass_matched;
              t->grass_high += pw.z() - w->terrain().height_m(static_cast<float>(pw.x()), static_cast<float>(pw.y())) > 0.3;
            }
          }
        }
      }
      t->ground += g;
      t->ground_matched += gm;
      t->ground_bad3 += gb3;
      if (gm > 2000) t->worst_frame_bad3 = std::fmax(t->worst_frame_bad3, static_cast<double>(gb3) / gm);
      ++t->frames;
    }
  }
}

TEST(StereoOnSim, MatcherFindsTexturedGroundWithin12mAndStrugglesWithScrubAndGrass) {
  LAGR_SKIP_UNDER_EMULATION();
  Tally t;
  for (const char* name : {"wooded-path", "cul-de-sac"}) score_course(name, &t);
  ASSERT_GT(t.frames, 20);
  const double bad3 = static_cast<double>(t.ground_bad3) / t.ground_matched;
  const double ground_bad1 = static_cast<double>(t.ground_bad1) / t.ground_matched;
  const double density = static_cast<double>(t.ground_matched) / t.ground;
  const double scrub_bad1 = static_cast<double>(t.scrub_bad1) / t.scrub_matched;
  const double grass_high = static_cast<double>(t.grass_high) / t.grass_matched;
  printf("stereo on sim, %d frames: ground <= 12 m: %.1f%% matched, bad3 %.2f%% (worst frame %.1f%%), bad1 %.1f%%; "
         "scrub 4-15 m: %.1f%% matched, bad1 %.1f%%; tall grass < 10 m: %.0f%% of matched points > 0.3 m up\n",
         t.frames, 100 * density, 100 * bad3, 100 * t.worst_frame_bad3, 100 * ground_bad1,
         100.0 * t.scrub_matched / t.scrub, 100 * scrub_bad1, 100 * grass_high);
  double band_matched[3], band_good1[3];
  for (int b = 0; b < 3; ++b) {
    band_matched[b] = t.band_px[b] ? static_cast<double>(t.band_matched[b]) / t.band_px[b] : 0.0;
    band_good1[b] = t.band_px[b] ? static_cast<double>(t.band_good1[b]) / t.band_px[b] : 0.0;
    printf("stereo on sim: scrub %.0f-%.0f m: %ld px, %.1f%% matched, %.1f%% matched within 1 px\n", kScrubBandsM[b],
           kScrubBandsM[b + 1], t.band_px[b], 100 * band_matched[b], 100 * band_good1[b]);
  }
  // The brief's bar: < 10% bad pixels (> 3 px) on textured ground within 12 m. Measured 0.27% over
  // all frames, 2.0% in the worst single frame.
  EXPECT_LT(bad3, 0.10);
  EXPECT_LT(t.worst_frame_bad3, 0.15);
  EXPECT_GT(density, 0.50);  // measured 79%: the textures give the matcher plenty to match
  // Brush is porous and its stems repeat: matches there are off by > 1 px several times as often
  // as on the ground (measured 26.3% vs 2.7%; at 10 m one pixel is 2 m of range).
  EXPECT_GT(scrub_bad1, 3 * ground_bad1);
  // By depth band. Close up the stems, twigs and leaves resolve and stereo finds the scrub (the
  // short-range loop stops before it): measured 77.3% matched, 70.5% within 1 px (81.1% and
  // 77.0% before the stems' gaps opened). Beyond 6 m the stems' period in the image falls to 3-8
  // px and the background shows between them: 59.3% matched, 46.7% within 1 px (94.5% and 88.2%
  // before); 3-6 m, the transition, 61.5% and 45.2%.
  for (int b = 0; b < 3; ++b) ASSERT_GT(t.band_px[b], 100000) << "band " << b;
  EXPECT_GT(band_matched[0], 0.70);
  EXPECT_GT(band_good1[0], 0.65);
  EXPECT_LT(band_good1[2], 0.55);
  EXPECT_GT(band_good1[0], band_good1[2] + 0.15);
  ASSERT_GT(t.grass_matched, 5000);
  // Tall grass is thin upright geometry: stereo puts a good share of it well above the ground,
  // where a height test calls it an obstacle (measured 32%).
  EXPECT_GT(grass_high, 0.15);
}

}  // namespace
}  // namespace lagr::sim
