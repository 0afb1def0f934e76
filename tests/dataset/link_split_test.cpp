#include "gnnav/dataset/link_split.h"

#include <gtest/gtest.h>

#include <set>

#include "gnnav/common/error.h"

namespace gnnav::dataset {
namespace {

CooccurrenceGraph ring(uint32_t n, uint32_t chords) {
  CooccurrenceGraph g;
  for (uint32_t i = 0; i < n; ++i) g.categories.push_back("c" + std::to_string(1000 + i));
  std::set<std::array<uint32_t, 2>> e;
  for (uint32_t i = 0; i < n; ++i) e.insert({std::min(i, (i + 1) % n), std::max(i, (i + 1) % n)});
  for (uint32_t i = 0; i < chords; ++i) e.insert({i % (n / 2), n / 2 + (i * 7) % (n / 2)});
  g.edges.assign(e.begin(), e.end());
  g.build_adjacency();
  return g;
}

TEST(LinkSplit, FollowsRandomLinkSplitSizesAndRules) {
  const auto g = ring(200, 300);
  const uint64_t ne = g.num_edges();
  const auto s = make_link_split(g, 0.85, 0.05, 0.10, 3);
  EXPECT_EQ(s.val_edges.size(), static_cast<size_t>(0.05 * static_cast<double>(ne)));
  EXPECT_EQ(s.test_edges.size(), static_cast<size_t>(0.10 * static_cast<double>(ne)));
  EXPECT_EQ(s.train_edges.size() + s.val_edges.size() + s.test_edges.size(), ne);
  std::set<uint32_t> all(s.train_edges.begin(), s.train_edges.end());
  all.insert(s.val_edges.begin(), s.val_edges.end());
  all.insert(s.test_edges.begin(), s.test_edges.end());
  EXPECT_EQ(all.size(), ne);
  EXPECT_EQ(s.val_negatives.size(), s.val_edges.size());
  EXPECT_EQ(s.test_negatives.size(), s.test_edges.size());
  std::set<std::array<uint32_t, 2>> negs;
  for (const auto* v : {&s.val_negatives, &s.test_negatives})
    for (const auto& p : *v) {
      EXPECT_LT(p[0], p[1]) << "no self loops, canonical order";
      EXPECT_FALSE(g.find_edge(p[0], p[1]).has_value()) << "a negative is never a true edge";
      EXPECT_TRUE(negs.insert(p).second) << "negatives are distinct";
    }
}

TEST(LinkSplit, IsDeterministicPerSeed) {
  const auto g = ring(100, 50);
  const auto a = make_link_split(g, 0.85, 0.05, 0.10, 11), b = make_link_split(g, 0.85, 0.05, 0.10, 11);
  EXPECT_EQ(a.test_edges, b.test_edges);
  EXPECT_EQ(a.test_negatives, b.test_negatives);
  const auto c = make_link_split(g, 0.85, 0.05, 0.10, 12);
  EXPECT_NE(a.test_edges, c.test_edges);
}

TEST(LinkSplit, DenseGraphsStillGetNegativesOrAClearError) {
  CooccurrenceGraph g;
  for (int i = 0; i < 6; ++i) g.categories.push_back(std::string(1, static_cast<char>('a' + i)));
  for (uint32_t u = 0; u < 6; ++u)
    for (uint32_t v = u + 1; v < 6; ++v)
      if (!(u == 0 && v == 5) && !(u == 1 && v == 4)) g.edges.push_back({u, v});
  g.build_adjacency();
  const auto s = make_link_split(g, 0.8, 0.0, 0.2, 0);  // 13 edges: 2 test, 2 non-edges
  EXPECT_EQ(s.test_negatives.size(), 2u);
  EXPECT_THROW(make_link_split(g, 0.6, 0.2, 0.2, 0), Error);
}

TEST(LinkSplit, ParsesFractions) {
  EXPECT_EQ(parse_split_fractions("0.85/0.05/0.10"), (std::array<double, 3>{0.85, 0.05, 0.10}));
  EXPECT_THROW(parse_split_fractions("0.8/0.1"), Error);
  EXPECT_THROW(parse_split_fractions("0.8/0.1/0.2"), Error);
  EXPECT_THROW(parse_split_fractions("a/b/c"), Error);
}

}  // namespace
}  // namespace gnnav::dataset
