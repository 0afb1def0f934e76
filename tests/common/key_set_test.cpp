#include "gnnav/common/key_set.h"

#include <gtest/gtest.h>

#include <unordered_set>

#include "gnnav/common/random.h"

namespace gnnav {
namespace {

TEST(KeySet, AnswersAsAnUnorderedSetDoes) {
  // Training-edge keys (u << 32) | v of a 500-node graph, the set's own worst case
  // (neighbouring keys probe neighbouring slots), then as many random queries.
  Rng rng(3);
  std::vector<uint64_t> keys;
  for (int i = 0; i < 20000; ++i) keys.push_back((rng.below(500) << 32) | rng.below(500));
  const KeySet set(keys);
  const std::unordered_set<uint64_t> want(keys.begin(), keys.end());
  for (uint64_t k : keys) ASSERT_TRUE(set.contains(k));
  size_t hits = 0;
  for (int i = 0; i < 100000; ++i) {
    const uint64_t q = (rng.below(500) << 32) | rng.below(500);
    ASSERT_EQ(set.contains(q), want.count(q) > 0) << q;
    hits += want.count(q);
  }
  EXPECT_GT(hits, 1000u);  // both answers were asked for
}

TEST(KeySet, EmptyAndTheReservedKey) {
  EXPECT_FALSE(KeySet().contains(0));
  EXPECT_FALSE(KeySet(std::vector<uint64_t>{}).contains(~uint64_t{0}));
  const KeySet set({~uint64_t{0}, 0, 7});
  EXPECT_TRUE(set.contains(~uint64_t{0}));
  EXPECT_TRUE(set.contains(0));
  EXPECT_TRUE(set.contains(7));
  EXPECT_FALSE(set.contains(8));
}

}  // namespace
}  // namespace gnnav
