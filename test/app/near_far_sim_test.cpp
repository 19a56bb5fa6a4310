// The near-to-far evaluation in simulation (app/near_far_sim.h) on a short run: the first 60 m of
// two courses' reference paths, a frame every 3 m, with the trained DBN (tables/dbn_weights).
// The figures are measured (README.md gives the full runs and the command) and asserted with a
// margin, as is the paper's claim where it holds here: the learned features beat raw YUV beyond
// 20 m (on cul-de-sac out to 80 m; past it they tie). Where they lose to the colour histograms
// (random:2) the floors say so.
#include "app/near_far_sim.h"

#include <cstdio>

#include <gtest/gtest.h>

#include "test/support/test_util.h"

namespace lagr::app {
namespace {

using longrange::kColourHistogram;
using longrange::kLearned;
using longrange::kRawYuv;

struct SimRunFigures {
  longrange::NearFarScores truth;
  longrange::SelfScoreReport self;
  SimNearFarStats stats;
};

bool run(const char* course, SimRunFigures* out) {
  SimNearFarOptions o;
  o.course = course;
  o.step_m = 3.0;
  o.max_frames = 20;
  static features::DbnWeights w;
  features::trained_dbn_weights(&w);
  longrange::FarFieldScore* score = new longrange::FarFieldScore();
  ImagePool pool;
  Error err;
  bool ok = pool.init(8u << 20, &err) == Status::kOk &&
            run_sim_near_far(o, w, score, &pool, &out->stats, &err) == Status::kOk;
  if (ok) {
    out->truth = score->truth_scores();
    out->self = score->self_report();
    char buf[8192];
    score->format_table(buf, sizeof buf);
    printf("%s: %d frames\n%s", course, out->stats.frames, buf);
  } else {
    ADD_FAILURE() << err.message;
  }
  delete score;
  return ok;
}

// measured[method][band - 1]: accuracy beyond 20 m (bands 20-40, 40-80, 80+), asserted 0.05 below.
void expect_measured(const longrange::NearFarScores& s, const double measured[3][3]) {
  const int methods[3] = {kLearned, kColourHistogram, kRawYuv};
  for (int m = 0; m < 3; ++m) {
    for (int b = 1; b < longrange::kEvalBands; ++b) {
      const longrange::BandScore& x = s.band[methods[m]][b];
      EXPECT_GT(x.windows, 500) << longrange::eval_method_name(methods[m]) << " band " << b;
      EXPECT_GE(x.accuracy(), measured[m][b - 1] - 0.05) << longrange::eval_method_name(methods[m]) << " band " << b;
    }
  }
}

// The learned features' accuracy above raw YUV's in the bands beyond 20 m up to last_band, by at
// least `margin`.
void expect_learned_beats_raw_yuv(const longrange::NearFarScores& s, double margin, int last_band) {
  for (int b = 1; b <= last_band; ++b) {
    EXPECT_GT(s.band[kLearned][b].accuracy(), s.band[kRawYuv][b].accuracy() + margin) << "band " << b;
  }
}

TEST(NearFarSim, CulDeSacShortRun) {
  LAGR_SKIP_UNDER_EMULATION();
  SimRunFigures r;
  ASSERT_TRUE(run("cul-de-sac", &r));
  EXPECT_EQ(r.stats.frames, 20);
  // Measured 997 windows, 659 of them obstacles (1772 and 1462 before the scrub's stems let the
  // background through: stereo now loses most scrub beyond ~6 m, so there is less to learn from).
  EXPECT_GT(r.truth.trained, 800);
  EXPECT_GT(r.truth.trained_obstacles, 500);
  // The supervisor teaches well (measured 0.983 here; 0.991 on the full run before the scrub change).
  EXPECT_GT(r.truth.supervisor.accuracy(), 0.95);
  // Measured (trained DBN) for 20-40, 40-80, 80+ m: learned features, colour histograms, raw YUV
  // (before the scrub change: {0.828, 0.752, 0.583}, {0.792, 0.654, 0.591}, {0.697, 0.559, 0.555}).
  const double measured[3][3] = {{0.812, 0.712, 0.556}, {0.596, 0.501, 0.507}, {0.738, 0.604, 0.560}};
  expect_measured(r.truth, measured);
  // The learned features beat both foils out to 80 m here (measured by 0.216 and 0.211 over the
  // histograms, 0.074 and 0.108 over raw YUV); past 80 m they tie with raw YUV (0.556 vs 0.560).
  for (int b = 1; b <= 2; ++b) {
    EXPECT_GT(r.truth.band[kLearned][b].accuracy(), r.truth.band[kColourHistogram][b].accuracy()) << "band " << b;
  }
  expect_learned_beats_raw_yuv(r.truth, 0.0, 2);
  // Self-scoring graded predictions from the first two bands as the robot drove on.
  EXPECT_GT(r.self.band[0].checked, 50);
  EXPECT_GT(r.self.band[1].checked, 50);
}

TEST(NearFarSim, RandomCourseShortRun) {
  LAGR_SKIP_UNDER_EMULATION();
  SimRunFigures r;
  ASSERT_TRUE(run("random:2", &r));
  EXPECT_EQ(r.stats.frames, 20);
  EXPECT_GT(r.truth.supervisor.accuracy(), 0.95);  // measured 0.963
  // Before the scrub change: {0.961, 0.941, 0.890}, {0.998, 0.989, 0.982}, {0.867, 0.800, 0.729}.
  const double measured[3][3] = {{0.930, 0.901, 0.788}, {0.986, 0.981, 0.965}, {0.841, 0.803, 0.770}};
  expect_measured(r.truth, measured);
  // Raw YUV is beaten by 0.089 and 0.098 out to 80 m, by 0.018 past it (0.094 .. 0.161 before the
  // scrub change); the colour histograms win on this course (README).
  expect_learned_beats_raw_yuv(r.truth, 0.05, 2);
  expect_learned_beats_raw_yuv(r.truth, 0.0, 3);
}

// The same run twice gives the same figures: rendering, stereo, the supervisor and the learner
// are deterministic for a seed.
TEST(NearFarSim, Deterministic) {
  LAGR_SKIP_UNDER_EMULATION();
  SimNearFarOptions o;
  o.course = "random:3";
  o.step_m = 4.0;
  o.max_frames = 4;
  static features::DbnWeights w;
  features::trained_dbn_weights(&w);
  int correct[2] = {};
  for (int k = 0; k < 2; ++k) {
    static longrange::FarFieldScore score[2];
    ImagePool pool;
    SimNearFarStats st;
    Error err;
    ASSERT_EQ(pool.init(8u << 20, &err), Status::kOk);
    ASSERT_EQ(run_sim_near_far(o, w, &score[k], &pool, &st, &err), Status::kOk) << err.message;
    const longrange::NearFarScores s = score[k].truth_scores();
    for (int b = 0; b < longrange::kEvalBands; ++b) correct[k] += s.band[kLearned][b].correct * (b + 1);
    EXPECT_GT(s.band[kLearned][1].windows, 50);
  }
  EXPECT_EQ(correct[0], correct[1]);
}

TEST(NearFarSim, RefusesABadCourseOrStep) {
  SimNearFarOptions o;
  o.course = "no-such-course";
  static features::DbnWeights w;
  features::random_dbn_weights(1, &w);
  longrange::FarFieldScore score;
  ImagePool pool;
  SimNearFarStats st;
  Error err;
  ASSERT_EQ(pool.init(8u << 20, &err), Status::kOk);
  EXPECT_EQ(run_sim_near_far(o, w, &score, &pool, &st, &err), Status::kNotFound);
  EXPECT_NE(std::string(err.message).find("no-such-course"), std::string::npos) << err.message;
  o.course = "cul-de-sac";
  o.step_m = 0;
  EXPECT_EQ(run_sim_near_far(o, w, &score, &pool, &st, &err), Status::kInvalidArgument);
}

}  // namespace
}  // namespace lagr::app
