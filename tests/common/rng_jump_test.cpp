#include "gnnav/common/rng_jump.h"

#include <gtest/gtest.h>

namespace gnnav {
namespace {

TEST(RngJump, LandsWhereTheDrawsWould) {
  for (uint64_t n :
       {uint64_t{0}, uint64_t{1}, uint64_t{2}, uint64_t{7}, uint64_t{64}, uint64_t{1000}, uint64_t{123457}}) {
    Rng drawn(42 + n);
    const Rng start = drawn;
    for (uint64_t i = 0; i < n; ++i) drawn.next();
    Rng jumped = RngJump(n).apply(start);
    EXPECT_EQ(jumped.state(), drawn.state()) << "n = " << n;
    EXPECT_EQ(jumped.next(), drawn.next()) << "n = " << n << ": the streams go on alike";
  }
}

TEST(RngJump, PiecesOfAStreamJoinUp) {
  // Two jumps of a and b are one of a + b, from any state.
  const Rng start(7);
  const Rng two = RngJump(5000).apply(RngJump(3000).apply(start));
  EXPECT_EQ(two.state(), RngJump(8000).apply(start).state());
  EXPECT_NE(two.state(), start.state());
}

}  // namespace
}  // namespace gnnav
