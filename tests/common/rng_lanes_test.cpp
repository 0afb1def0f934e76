// draw_threshold_lanes (common/rng_lanes.h) against the scalar generator: the same bytes and
// the same final states, for thresholds at and inside the ends of their range.
#include "gnnav/common/rng_lanes.h"

#include <gtest/gtest.h>

#include <vector>

namespace gnnav {
namespace {

TEST(RngLanes, DrawsWhatEachStreamDrawsOneAtATime) {
  const size_t count = 1237;
  for (uint64_t threshold : {uint64_t{0}, uint64_t{1}, uint64_t{5033165}, uint64_t{1} << 23, uint64_t{1} << 24}) {
    std::array<Rng, kRngLanes> lanes{Rng(1), Rng(2), Rng(3), Rng(4), Rng(5), Rng(6), Rng(7), Rng(8)};
    std::array<Rng, kRngLanes> scalar = lanes;
    std::vector<std::vector<uint8_t>> got(kRngLanes, std::vector<uint8_t>(count, 7));
    std::array<uint8_t*, kRngLanes> out{};
    for (size_t s = 0; s < kRngLanes; ++s) out[s] = got[s].data();
    draw_threshold_lanes(lanes, out, count, threshold);
    size_t ones = 0;
    for (size_t s = 0; s < kRngLanes; ++s) {
      for (size_t i = 0; i < count; ++i) {
        const uint8_t want = (scalar[s].next() >> 40) >= threshold;
        ASSERT_EQ(got[s][i], want) << "stream " << s << ", draw " << i << ", threshold " << threshold;
        ones += want;
      }
      EXPECT_EQ(lanes[s].state(), scalar[s].state()) << "stream " << s << ", threshold " << threshold;
    }
    if (threshold == 5033165) {  // p = 0.3: about 70% kept
      EXPECT_GT(ones, kRngLanes * count * 6 / 10);
      EXPECT_LT(ones, kRngLanes * count * 8 / 10);
    }
  }
}

}  // namespace
}  // namespace gnnav
