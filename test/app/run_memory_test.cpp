// The peak resident memory of a simulated `lagr run`, measured in a fresh process: the lagr binary
// built beside this test, fork + exec'd (a forked copy of the test binary would carry the test's
// own pages, and ru_maxrss keeps the pre-exec peak), reporting its own VmHWM on its `memory:` line.
// Memory is not timing: the figure does not depend on the machine's load, so it is asserted.

#include <cstdlib>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "test/support/built_lagr.h"
#include "test/support/test_util.h"

namespace lagr::app {
namespace {

// The budget a short simulated run's peak must stay under (MiB), simulated world and cameras
// included: 3 simulated seconds touch nearly all a run will (a whole run adds a few MiB as the
// classifier rings fill). Measured 2026-12-22, since both heads feed the long range (the second
// head's pyramid and classifier rings are now touched; the heads share one stereo supervisor):
// wooded-path 76.8, cul-de-sac 84.5 (long range on).
// The goal is 64 MiB; README "What falls short" says what is left.
constexpr double kRunPeakBudgetMib = 86.0;
// The controller's and the run's share (everything after the simulator's start-up): 31.8 and 31.9.
constexpr double kControllerBudgetMib = 36.0;

// True when this binary was built with a sanitizer: its shadow memory makes RSS another figure.
constexpr bool kSanitized =
#if defined(__SANITIZE_ADDRESS__) || defined(__SANITIZE_THREAD__)
    true;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
    true;
#else
    false;
#endif
#else
    false;
#endif

// The value after ` key=` on the `memory:` line, or -1.
double memory_field(const std::string& out, const std::string& key) {
  const size_t line = out.find("\nmemory: ");
  if (line == std::string::npos) return -1;
  const size_t k = out.find(" " + key + "=", line);
  if (k == std::string::npos || k > out.find('\n', line + 1)) return -1;
  return atof(out.c_str() + k + key.size() + 2);
}

void expect_run_within_budget(const std::string& course) {
  if (testing::under_emulation() || kSanitized) {
    printf("skip: %s: resident memory under %s is not the product's\n",
           ::testing::UnitTest::GetInstance()->current_test_info()->name(),
           kSanitized ? "a sanitizer" : "emulation");
    GTEST_SKIP() << "RSS means something else here";
  }
  if (!testing::file_exists(testing::built_lagr_path())) GTEST_SKIP() << testing::built_lagr_path() << " is not built";
  const std::string dir = testing::scratch_dir("run_memory_" + course);
  const int rc = testing::exec_built_lagr({"run", "--course", course, "--max-time-s", "3", "--snapshots", "1", "--out", dir},
                           dir + "/out.txt");
  const std::string out = testing::read_file(dir + "/out.txt");
  ASSERT_EQ(rc, 1) << out;  // 1: the goal is not reached in 3 s
  const double peak = memory_field(out, "peak_rss_mib");
  const double start = memory_field(out, "start"), simulator = memory_field(out, "simulator");
  ASSERT_GT(peak, 0) << out;
  ASSERT_GT(simulator, 0) << out;
  printf("%s: peak %.1f MiB, simulator %.1f, controller and run %.1f\n", course.c_str(), peak, simulator,
         peak - start - simulator);
  EXPECT_LE(peak, kRunPeakBudgetMib) << out;
  EXPECT_LE(peak - start - simulator, kControllerBudgetMib) << out;
}

TEST(RunMemory, WoodedPathPeakWithinBudget) { expect_run_within_budget("wooded-path"); }
TEST(RunMemory, CulDeSacPeakWithinBudget) { expect_run_within_budget("cul-de-sac"); }

}  // namespace
}  // namespace lagr::app
