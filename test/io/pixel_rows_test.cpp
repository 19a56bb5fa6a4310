// widen_row_u8_to_u16 in place: every length from 0 to 100 (below, at and past its 8-sample
// step and the 16-sample threshold where the step starts), seeded values.
#include <cstring>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "io/pixel_rows.h"
#include "test/support/test_util.h"

namespace lagr::io {
namespace {

TEST(PixelRows, WidenU8ToU16InPlaceKeepsEveryValueAtEveryLength) {
  const uint64_t seed = testing::test_seed(61);
  std::mt19937 rng(static_cast<uint32_t>(seed));
  for (size_t n = 0; n <= 100; ++n) {
    std::vector<uint8_t> row(2 * n + 1, 0xEE);
    std::vector<uint8_t> want(n);
    for (size_t i = 0; i < n; ++i) row[i] = want[i] = static_cast<uint8_t>(rng());
    widen_row_u8_to_u16(row.data(), n);
    for (size_t i = 0; i < n; ++i) {
      uint16_t v;
      std::memcpy(&v, row.data() + 2 * i, sizeof v);
      ASSERT_EQ(v, want[i]) << "n=" << n << " i=" << i << " seed=" << seed;
    }
    EXPECT_EQ(row[2 * n], 0xEE) << "n=" << n << ": wrote past the row";
  }
}

}  // namespace
}  // namespace lagr::io
