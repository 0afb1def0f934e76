#include "gnnav/common/string_order.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <vector>

namespace gnnav {
namespace {

// Strings that share long prefixes, differ only past byte 8, hold NUL and 0xff bytes, or are
// prefixes of each other: sort_by_name must order them as std::string's comparison does.
TEST(StringOrder, SortsAsTheStringsCompare) {
  std::mt19937 rng(5);
  const std::string alphabet("ab\0\xff", 4);
  std::vector<std::string> names = {"",
                                    std::string(1, '\0'),
                                    "a",
                                    "a ",
                                    "a" + std::string(1, '\0'),
                                    "abcdefgh",
                                    "abcdefgh" + std::string(1, '\0'),
                                    "abcdefghi",
                                    "abcdefgg~"};
  for (int i = 0; i < 3000; ++i) {
    std::string s = i % 3 == 0 ? "abcdefgh" : "";
    for (size_t n = rng() % 12; n > 0; --n) s.push_back(alphabet[rng() % alphabet.size()]);
    names.push_back(s);
  }
  std::vector<uint32_t> ids(names.size());
  for (uint32_t i = 0; i < ids.size(); ++i) ids[i] = i;
  sort_by_name(ids, [&](uint32_t i) { return std::string_view(names[i]); });
  std::vector<std::string> sorted = names;
  std::sort(sorted.begin(), sorted.end());
  ASSERT_EQ(ids.size(), sorted.size());
  for (size_t i = 0; i < ids.size(); ++i) EXPECT_EQ(names[ids[i]], sorted[i]) << "position " << i;
}

TEST(StringOrder, PrefixesOrderAsTheirStrings) {
  EXPECT_LT(order_prefix("ab"), order_prefix("abc"));
  EXPECT_LT(order_prefix("ab"), order_prefix("b"));
  EXPECT_LT(order_prefix("a\x7f"), order_prefix("a\x80"));          // bytes compare unsigned
  EXPECT_EQ(order_prefix("abcdefgh1"), order_prefix("abcdefgh2"));  // only the first 8 bytes
}

}  // namespace
}  // namespace gnnav
