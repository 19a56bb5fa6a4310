// `lagr run --trace 3`: the map about the robot after each long-range frame (app/route_trace.h),
// read from a real simulated run of the lagr binary built beside this test.

#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test/support/built_lagr.h"
#include "test/support/test_util.h"

namespace lagr::app {
namespace {

constexpr int kSide = 25;  // 12.5 m at 0.5 m

struct MapBlock {
  std::vector<std::string> map, planner, truth;
};

// Every block of `map t=` rows in the output, split into its three columns.
std::vector<MapBlock> map_blocks(const std::string& out) {
  std::vector<MapBlock> blocks;
  std::string last_t;
  size_t at = 0;
  while ((at = out.find("\nmap t=", at)) != std::string::npos) {
    const size_t end = out.find('\n', at + 1);
    const std::string line = out.substr(at + 1, end - at - 1);
    at = end;
    const std::string t = line.substr(0, line.find(' ', 4));
    if (t != last_t) blocks.emplace_back();
    last_t = t;
    const size_t cols = line.find("  ");
    if (cols == std::string::npos || line.size() < cols + 2 + 3 * kSide + 4) continue;
    const std::string body = line.substr(cols + 2);
    blocks.back().map.push_back(body.substr(0, kSide));
    blocks.back().planner.push_back(body.substr(kSide + 2, kSide));
    blocks.back().truth.push_back(body.substr(2 * kSide + 4, kSide));
  }
  return blocks;
}

TEST(RunMapTrace, ShowsTheMapThePlannersViewAndTheTruthAboutTheRobot) {
  LAGR_SKIP_UNDER_EMULATION();  // fork + exec of the built binary, as the other run tests
  if (!testing::file_exists(testing::built_lagr_path())) GTEST_SKIP() << testing::built_lagr_path() << " is not built";
  const std::string dir = testing::scratch_dir("run_map_trace");
  const int rc = testing::exec_built_lagr({"run", "--max-time-s", "3", "--trace", "3", "--snapshots", "0", "--out", dir},
                                          dir + "/out.txt");
  ASSERT_EQ(rc, 1) << testing::read_file(dir + "/out.txt");  // 1: the goal is not reached in 3 s
  const std::vector<MapBlock> blocks = map_blocks(testing::read_file(dir + "/out.txt"));
  // 3 s at the default 2 Hz: a block after each long-range frame (the first at 1 s).
  ASSERT_GE(blocks.size(), 3u);
  for (const MapBlock& b : blocks) {
    ASSERT_EQ(b.map.size(), static_cast<size_t>(kSide));
    ASSERT_EQ(b.truth.size(), static_cast<size_t>(kSide));
    EXPECT_EQ(b.map[kSide / 2][kSide / 2], '@');
    EXPECT_EQ(b.planner[kSide / 2][kSide / 2], '@');
    EXPECT_EQ(b.truth[kSide / 2][kSide / 2], '@');
  }
  // wooded-path starts on its trail (dirt) in a patch of short grass, scrub walls ahead.
  const MapBlock& last = blocks.back();
  int dirt = 0, grass = 0, scrub = 0, known = 0, grown = 0, walls = 0, kept = 0;
  for (int j = 0; j < kSide; ++j) {
    for (int i = 0; i < kSide; ++i) {
      const char t = last.truth[j][i], m = last.map[j][i], p = last.planner[j][i];
      dirt += t == 'd';
      grass += t == 'g';
      scrub += t == 's';
      known += m != '.' && m != '@' && m != ' ';
      // The planner's view grows the walls. It is the published field, solved on the map of the
      // frame before (the latency the short range steers with), so a wall seen this frame may be
      // missing from it: most walls are there.
      // Walls are lethal ('#') or, an obstacle not filling its window, the dearest ground ('9').
      if (m != '@' && m != ' ') {
        walls += m == '#' || m == '9';
        kept += (m == '#' || m == '9') && (p == '#' || (p >= '7' && p <= '9'));  // lethal or dear there
        grown += p == '#' && m != '#';
      }
    }
  }
  EXPECT_GT(dirt, 5);
  EXPECT_GT(grass, 20);
  EXPECT_GT(scrub, 5);
  EXPECT_GT(known, 20) << "three seconds of stereo leave the map empty about the robot";
  EXPECT_GT(grown, 0) << "no wall grew in the planner's view";
  printf("map trace: %d wall cells, %d of them walls in the planner's view, %d grown\n", walls, kept, grown);
  ASSERT_GT(walls, 5);
  // Half: a dear wall cell is mixed evidence, which a frame's labels move more than a lethal
  // one's, so more of them are unseen or cheaper in the frame before's view (3 s of wooded-path
  // on 2026-12-22: 6 of 10, the rest '.', '.', '3', '5'; 3 of 4 when only lethal cells were walls).
  EXPECT_GE(kept, walls / 2) << "the planner's view lost the map's walls";
}

}  // namespace
}  // namespace lagr::app
