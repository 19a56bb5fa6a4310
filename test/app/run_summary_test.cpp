// `lagr run`'s summary.json carries the far field's figures: by distance band against the
// simulator's truth (learned features beside the colour-histogram and raw-YUV foils) and
// self-scored; a run without long range says so with null.
#include <string>

#include <gtest/gtest.h>

#include "test/support/run_child.h"
#include "test/support/test_util.h"

namespace lagr::app {
namespace {

// The text of the first JSON number after `"key":` at or after `from`, or -1 when absent.
double number_after(const std::string& json, const std::string& key, size_t from = 0) {
  const size_t k = json.find("\"" + key + "\":", from);
  if (k == std::string::npos) return -1;
  return std::stod(json.substr(k + key.size() + 3));
}

TEST(RunSummary, FarFieldFiguresByBandAgainstTruthAndSelfScored) {
  LAGR_SKIP_UNDER_EMULATION();
  const std::string dir = testing::scratch_dir("run_summary_on");
  const int rc = testing::run_command({"run", "--max-time-s", "5", "--snapshots", "0", "--out", dir}, dir + "/out.txt");
  ASSERT_EQ(rc, 1) << testing::read_file(dir + "/out.txt");  // 1: the goal is not reached in 5 s
  const std::string json = testing::read_file(dir + "/summary.json");
  const size_t far = json.find("\"far_field\": {");
  ASSERT_NE(far, std::string::npos) << json;
  const double frames = number_after(json, "frames", far);
  EXPECT_GE(frames, 3) << json;  // 2 Hz once the first GPS fix is in
  // Every classified frame is scored; a frame whose supervisor fits no ground plane is not
  // classified (as where the robot faces a scrub wall), so a few may be missing.
  const double lr_frames = number_after(json, "long_range_frames");
  EXPECT_LE(frames, lr_frames);
  EXPECT_GE(frames, 0.8 * lr_frames);
  // Truth: every band is there, and far windows were scored for all three predictors.
  const size_t truth = json.find("\"truth\": {", far);
  ASSERT_NE(truth, std::string::npos);
  double beyond_20 = 0;
  for (const char* band : {"20_40", "40_80", "80_plus"}) {
    const size_t b = json.find(std::string("\"") + band + "\": {", truth);
    ASSERT_NE(b, std::string::npos) << band;
    beyond_20 += number_after(json, "windows", b);
    for (const char* who : {"learned", "colour_histogram", "raw_yuv"}) {
      const double acc = number_after(json, "accuracy", json.find(std::string("\"") + who + "\"", b));
      EXPECT_GE(acc, 0.0) << band << " " << who;
      EXPECT_LE(acc, 1.0) << band << " " << who;
    }
  }
  EXPECT_GT(beyond_20, 1000) << json;
  EXPECT_NE(json.find("\"self_scored\": {", far), std::string::npos);
  EXPECT_GT(number_after(json, "recorded", far), 1000);
}

TEST(RunSummary, NoLongRangeNoFarField) {
  LAGR_SKIP_UNDER_EMULATION();
  const std::string dir = testing::scratch_dir("run_summary_off");
  const int rc = testing::run_command({"run", "--max-time-s", "2", "--long-range", "off", "--snapshots", "0", "--out", dir},
                                      dir + "/out.txt");
  ASSERT_EQ(rc, 1) << testing::read_file(dir + "/out.txt");
  const std::string json = testing::read_file(dir + "/summary.json");
  EXPECT_NE(json.find("\"far_field\": null"), std::string::npos) << json;
  EXPECT_EQ(number_after(json, "long_range_frames"), 0);
}

}  // namespace
}  // namespace lagr::app
