// The interner's batch path against one string at a time: the same ids, counts and strings.
#include "gnnav/dataset/string_interner.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

namespace gnnav::dataset {
namespace {

// Strings of every length from 0 to 40 (short ones live in the cache lines, long ones only in
// the table), with NUL and high bytes, so that zero padding or a bad partial load would show.
std::vector<std::string> distinct_strings(size_t n, std::mt19937& rng) {
  std::vector<std::string> out;
  for (size_t i = 0; i < n; ++i) {
    std::string s(i % 41, 'x');
    for (char& c : s) c = static_cast<char>(rng() % 4 == 0 ? rng() % 256 : 'a' + rng() % 3);
    out.push_back(s + std::to_string(i / 41));  // distinct whatever the random bytes
  }
  return out;
}

TEST(StringInterner, ABatchGivesTheIdsAndCountsOfOneStringAtATime) {
  std::mt19937 rng(7);
  const std::vector<std::string> pool = distinct_strings(20000, rng);
  // A skewed draw, as names are: many repeats, and more distinct strings than cache lines.
  std::vector<std::string_view> draws;
  for (int i = 0; i < 200000; ++i) {
    const size_t k = static_cast<size_t>(pool.size() * std::pow(std::uniform_real_distribution<>(0, 1)(rng), 3));
    draws.push_back(pool[k]);
  }
  StringInterner one, batch;
  std::vector<uint32_t> want, got;
  for (std::string_view s : draws) want.push_back(one.intern(s));
  for (size_t i = 0; i < draws.size();) {
    const size_t n = std::min<size_t>(rng() % 300, draws.size() - i);  // batches of 0 to 299
    got.resize(i + n);
    batch.intern_batch(draws.data() + i, n, got.data() + i);
    i += n;
  }
  ASSERT_EQ(got, want);
  ASSERT_EQ(batch.size(), one.size());
  for (uint32_t id = 0; id < one.size(); ++id) {
    EXPECT_EQ(batch.str(id), one.str(id));
    EXPECT_EQ(batch.count(id), one.count(id));
    EXPECT_EQ(batch.find(one.str(id)), id);
  }
}

// Every string of up to 7 bytes over {0x00, 0x01, 0x80, 0xff}, and random longer ones over it:
// all distinct, so each must get a new id. A cache line key that lost or merged a byte would
// give two of them one line and a false hit.
TEST(StringInterner, EveryDistinctShortStringGetsItsOwnId) {
  const char alphabet[] = {'\x00', '\x01', '\x80', '\xff'};
  std::vector<std::string> strings = {""};
  for (size_t begin = 0, len = 1; len <= 7; ++len) {
    const size_t end = strings.size();
    for (size_t i = begin; i < end; ++i)
      for (char c : alphabet) strings.push_back(strings[i] + c);
    begin = end;
  }
  std::mt19937 rng(3);
  for (size_t len = 8; len <= 30; ++len)
    for (int i = 0; i < 3000; ++i) {
      std::string s(len, '\0');
      for (char& c : s) c = alphabet[rng() % 4];
      strings.push_back(s);
    }
  std::sort(strings.begin(), strings.end());
  strings.erase(std::unique(strings.begin(), strings.end()), strings.end());
  std::vector<std::string_view> views(strings.begin(), strings.end());
  std::vector<uint32_t> ids(views.size());
  StringInterner t;
  t.intern_batch(views.data(), views.size(), ids.data());
  ASSERT_EQ(t.size(), views.size());
  for (uint32_t i = 0; i < ids.size(); ++i)
    ASSERT_EQ(ids[i], i) << "string " << i << " of " << views[i].size() << " bytes";
}

TEST(StringInterner, StringsThatDifferOnlyInTrailingZeroBytesAreDistinct) {
  StringInterner t;
  const std::vector<std::string_view> s = {std::string_view("ab", 2), std::string_view("ab\0", 3),
                                           std::string_view("ab\0\0\0\0\0\0\0", 9), std::string_view("", 0)};
  std::vector<uint32_t> ids(s.size());
  t.intern_batch(s.data(), s.size(), ids.data());
  EXPECT_EQ(ids, (std::vector<uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(t.intern(std::string_view("ab\0", 3)), 1u);
  EXPECT_EQ(t.count(1), 2u);
}

}  // namespace
}  // namespace gnnav::dataset
