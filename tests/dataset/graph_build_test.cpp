#include "gnnav/dataset/graph_builder.h"

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/dataset/graph_file.h"
#include "gnnav/dataset/predicates.h"
#include "test_data.h"

namespace gnnav::dataset {
namespace {

namespace fs = std::filesystem;

// Per-predicate counts of the edge between two categories ({} when there is no edge).
std::map<std::string, uint64_t> counts(const CooccurrenceGraph& g, const std::string& a, const std::string& b) {
  auto u = g.find_category(a), v = g.find_category(b);
  if (!u || !v) return {};
  auto e = g.find_edge(*u, *v);
  if (!e) return {};
  std::map<std::string, uint64_t> out;
  for (uint64_t k = g.edge_count_begin[*e]; k < g.edge_count_begin[*e + 1]; ++k)
    out[g.predicates[g.edge_count_predicate[k]]] = g.edge_count_value[k];
  return out;
}

GraphBuildOptions first5(const std::string& predicates, uint64_t min_count) {
  GraphBuildOptions o;
  o.vg_files = {(testing::shared_data() / "vg/official_first5/relationships_first5.json").string()};
  o.predicates = predicates;
  o.min_count = min_count;
  o.progress = false;
  return o;
}

// Expectations worked out by hand from relationships_first5.json (images 1-5):
//   man-shirt:  image 1 "man has shirt" x2, "man WEARING shirt", "man IN shirt", "shirt ON man"
//   tree-road:  image 2 "tree along road" x3, "tree next to road" x3
//   building-window: image 2 "building has window" x5, image 1 "building with windows"
//   cable-floor: image 3 "cables ON floor", "cable ON floor" x2; image 5 "cables ON floor" x2
//   book-shelf: image 5 "books ON shelf", "books ON shelves" x2
//   multiple outlet-plug: image 3 "multiple outlet has plug" x4
//   man-sneaker: image 1 "man wears sneakers" x2, image 2 once
TEST(GraphBuild, FirstFiveImagesPairCountsByHand) {
  GNNAV_REQUIRE_SHARED("vg/official_first5/relationships_first5.json");
  auto r = build_cooccurrence_graph(first5("all", 1));  // min count 1: every counted pair is an edge
  const auto& g = r.graph;
  EXPECT_EQ(r.summary.images, 5u);
  EXPECT_EQ(r.summary.relationships, 158u);
  EXPECT_EQ(r.summary.skipped.total(), 0u);
  using M = std::map<std::string, uint64_t>;
  EXPECT_EQ(counts(g, "man", "shirt"), (M{{"has", 2}, {"wearing", 1}, {"in", 1}, {"on", 1}}));
  EXPECT_EQ(counts(g, "road", "tree"), (M{{"along", 3}, {"next to", 3}}));
  EXPECT_EQ(counts(g, "building", "window"), (M{{"has", 5}, {"with", 1}}));
  EXPECT_EQ(counts(g, "cable", "floor"), (M{{"on", 5}}));
  EXPECT_EQ(counts(g, "book", "shelf"), (M{{"on", 3}}));
  EXPECT_EQ(counts(g, "multiple outlet", "plug"), (M{{"has", 4}}));
  EXPECT_EQ(counts(g, "man", "sneaker"), (M{{"wears", 3}}));
  EXPECT_EQ(counts(g, "glasses", "man"), (M{{"has", 1}, {"wearing", 2}}));  // "glasses" keeps its s
  // Edges are symmetric and the counts are the same seen from either side.
  EXPECT_EQ(counts(g, "shirt", "man"), counts(g, "man", "shirt"));
}

TEST(GraphBuild, FirstFiveImagesEdgeRules) {
  GNNAV_REQUIRE_SHARED("vg/official_first5/relationships_first5.json");
  auto any = build_cooccurrence_graph(first5("all", 4));
  // Some single predicate more than three times: has 5, on 5, has 4.
  std::vector<std::array<std::string, 2>> want_any = {
      {"building", "window"}, {"cable", "floor"}, {"multiple outlet", "plug"}};
  ASSERT_EQ(any.graph.num_edges(), want_any.size());
  for (const auto& [a, b] : want_any) EXPECT_FALSE(counts(any.graph, a, b).empty()) << a << "-" << b;
  auto total_opt = first5("all", 4);
  total_opt.edge_rule = GraphBuildOptions::EdgeRule::kTotal;
  auto total = build_cooccurrence_graph(total_opt);
  // The sum over predicates adds man-shirt (5) and road-tree (6).
  EXPECT_EQ(total.graph.num_edges(), 5u);
  EXPECT_FALSE(counts(total.graph, "man", "shirt").empty());
  EXPECT_FALSE(counts(total.graph, "road", "tree").empty());
  // Spatial predicates only (the default): cable-floor is the one pair on 5.
  auto spatial = build_cooccurrence_graph(first5("spatial", 4));
  ASSERT_EQ(spatial.graph.num_edges(), 1u);
  EXPECT_EQ(counts(spatial.graph, "cable", "floor"), (std::map<std::string, uint64_t>{{"on", 5}}));
  EXPECT_GT(spatial.summary.excluded_predicate, 0u);
}

GraphBuildOptions tsv_options(const std::vector<std::string>& texts) {
  GraphBuildOptions o;
  o.progress = false;
  o.predicates = "all";
  static int serial = 0;
  fs::path dir = fs::temp_directory_path() / ("gnnav_build_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  for (const auto& t : texts) {
    fs::path p = dir / ("t" + std::to_string(serial++) + ".tsv");
    write_file_atomically(p, t);
    o.count_files.push_back(p.string());
  }
  return o;
}

TEST(GraphBuild, MergesSourcesWithMaxOrSum) {
  const std::string a =
      "subject\tpredicate\tobject\tcount\nknife\ton\tcountertop\t3\nKnives\ton\tCounterTop\t0\ncup\ton\ttable\t9\n";
  const std::string b = "a\tb\tcount\nknife\tcountertop\t2\nplate\tplate\t50\n";
  const std::string c = "subject\tpredicate\tobject\tcount\nknife\ton\tcountertop\t2\n";
  auto o = tsv_options({a, b, c});
  o.merge = GraphBuildOptions::MergePolicy::kMax;
  auto mx = build_cooccurrence_graph(o);
  using M = std::map<std::string, uint64_t>;
  EXPECT_TRUE(counts(mx.graph, "countertop", "knife").empty());  // max(3, 2) = 3 < 4 under "on"
  EXPECT_EQ(counts(mx.graph, "cup", "table"), (M{{"on", 9}}));
  EXPECT_EQ(mx.summary.excluded_self_pair, 50u);
  o.merge = GraphBuildOptions::MergePolicy::kSum;
  auto sum = build_cooccurrence_graph(o);
  // on: 3 + 0 + 2 = 5 (names normalise to the same pair); (any): 2 from the pair table.
  EXPECT_EQ(counts(sum.graph, "countertop", "knife"), (M{{"on", 5}, {"(any)", 2}}));
}

// How many of an edge's `predicate` relationships had `subject` as their subject.
uint64_t with_subject(const CooccurrenceGraph& g, const std::string& subject, const std::string& object,
                      const std::string& predicate) {
  const uint32_t s = *g.find_category(subject), o = *g.find_category(object);
  const uint32_t e = *g.find_edge(s, o);
  for (uint64_t k = g.edge_count_begin[e]; k < g.edge_count_begin[e + 1]; ++k)
    if (g.predicates[g.edge_count_predicate[k]] == predicate)
      return s < o ? g.edge_count_forward[k] : g.edge_count_value[k] - g.edge_count_forward[k];
  return 0;
}

// "cup on table" x6 and "table under cup" x1 ... the direction survives renumbering (table's id
// is interned first here, then the vocabulary is sorted) and summing.
TEST(GraphBuild, RecordsWhichCategoryWasTheSubject) {
  const std::string a =
      "subject\tpredicate\tobject\tcount\ntable\tunder\tcup\t4\ncup\ton\ttable\t6\ntable\ton\tcup\t1\n";
  auto o = tsv_options({a});
  auto r = build_cooccurrence_graph(o);
  ASSERT_EQ(r.graph.edge_count_forward.size(), r.graph.edge_count_value.size());
  EXPECT_EQ(with_subject(r.graph, "cup", "table", "on"), 6u);
  EXPECT_EQ(with_subject(r.graph, "table", "cup", "on"), 1u);
  EXPECT_EQ(with_subject(r.graph, "table", "cup", "under"), 4u);
  EXPECT_EQ(with_subject(r.graph, "cup", "table", "under"), 0u);
}

// The AI2-THOR class table says "CounterTop" and "TableTop", VG150 "counter" and "table": with
// merge_same_things they are one category each, spelt as first named.
TEST(GraphBuild, MergesCategoriesThatNameTheSameThing) {
  const std::string thor = "a\tb\tcount\nKnife\tCounterTop\t5\nBook\tTableTop\t4\n";
  const std::string vg =
      "subject\tpredicate\tobject\tcount\nknife\ton\tcounter\t7\nbook\ton\ttable\t3\ncounter\tnear\tcountertop\t2\n"
      "desk\tnear\ttable\t5\n";
  auto o = tsv_options({thor, vg});
  o.merge_same_things = true;
  auto r = build_cooccurrence_graph(o);
  const auto& g = r.graph;
  EXPECT_TRUE(g.find_category("countertop").has_value());
  EXPECT_FALSE(g.find_category("counter").has_value());
  EXPECT_FALSE(g.find_category("table").has_value());
  using M = std::map<std::string, uint64_t>;
  EXPECT_EQ(counts(g, "countertop", "knife"), (M{{"(any)", 5}, {"on", 7}}));
  EXPECT_EQ(counts(g, "book", "tabletop"), (M{{"(any)", 4}, {"on", 3}}));
  EXPECT_EQ(with_subject(g, "book", "tabletop", "on"), 3u);
  EXPECT_EQ(counts(g, "desk", "tabletop"), (M{{"near", 5}}));  // a kind of table stays a category of its own
  EXPECT_EQ(r.summary.merged_categories, 2u);
  EXPECT_EQ(r.summary.excluded_self_pair, 2u);  // counter near countertop became a self pair
  // The merged category lists the raw names of both, with their counts from both tables, the
  // most frequent first (counter: 7 + 2 from the VG table).
  EXPECT_NE(r.categories_tsv.find("\tcounter (9); CounterTop (5); countertop (2)\n"), std::string::npos)
      << r.categories_tsv;
  EXPECT_NE(r.categories_tsv.find("\ttable (8); TableTop (4)\n"), std::string::npos) << r.categories_tsv;
  o.merge_same_things = false;
  EXPECT_TRUE(build_cooccurrence_graph(o).graph.find_category("counter").has_value());
}

// A robot's own labels become categories with no relationship at all (isolated nodes), unless
// they name a category the counts already have (then they merge into it, which keeps its
// spelling); a line that is not one name is an error naming the file and the line.
TEST(GraphBuild, ExtraCategoriesJoinTheVocabularyAsIsolatedNodes) {
  const std::string thor = "a\tb\tcount\nKnife\tCounterTop\t5\n";
  const std::string vg = "subject\tpredicate\tobject\tcount\nknife\ton\tcounter\t7\n";
  auto o = tsv_options({thor, vg});
  o.merge_same_things = true;
  const fs::path labels = fs::temp_directory_path() / ("gnnav_extra_" + std::to_string(::getpid()) + ".txt");
  write_file_atomically(labels, "# a detector's labels\nSideTable\nCounterTop\nKnives\n\nShelvingUnit\n");
  o.extra_category_files = {labels.string()};
  const auto r = build_cooccurrence_graph(o);
  const auto& g = r.graph;
  for (const char* name : {"side table", "shelving unit"}) {
    const auto c = g.find_category(name);
    ASSERT_TRUE(c.has_value()) << name;
    EXPECT_EQ(g.degree(*c), 0u) << name;
    EXPECT_EQ(g.category_frequency[*c], 0u) << name;
  }
  EXPECT_EQ(g.num_nodes(), 4u);  // countertop and knife as before, and the two new ones
  EXPECT_FALSE(g.find_category("knive").has_value());
  EXPECT_EQ(counts(g, "countertop", "knife"), (std::map<std::string, uint64_t>{{"(any)", 5}, {"on", 7}}));
  EXPECT_NE(r.categories_tsv.find("side table\t0\t0\tSideTable (0)"), std::string::npos) << r.categories_tsv;

  write_file_atomically(labels, "SideTable\nchair,stool\n");
  try {
    build_cooccurrence_graph(o);
    ADD_FAILURE() << "a line with two names was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(labels.string() + ":2: expected one name per line"), std::string::npos)
        << e.what();
  }
  fs::remove(labels);
  // AI2-THOR's object_types.csv: the first column, without the states that exist only after an
  // interaction (a sliced tomato is a tomato).
  const fs::path csv = fs::temp_directory_path() / ("gnnav_extra_" + std::to_string(::getpid()) + ".csv");
  write_file_atomically(csv,
                        "objectType,onlyAfterInteraction,receptacle\nSideTable,False,True\nTomatoSliced,True,False\n");
  o.extra_category_files = {csv.string()};
  const auto from_csv = build_cooccurrence_graph(o).graph;
  fs::remove(csv);
  EXPECT_TRUE(from_csv.find_category("side table").has_value());
  EXPECT_FALSE(from_csv.find_category("tomato sliced").has_value());
  EXPECT_EQ(from_csv.num_nodes(), 3u);
}

TEST(GraphBuild, MinCategoryCountDropsRareCategories) {
  auto o = tsv_options({"subject\tpredicate\tobject\tcount\ncup\ton\ttable\t9\nspork\ton\ttable\t5\n"});
  o.min_category_count = 6;
  auto r = build_cooccurrence_graph(o);
  EXPECT_FALSE(r.graph.find_category("spork").has_value());
  EXPECT_TRUE(r.graph.find_category("cup").has_value());
  EXPECT_EQ(r.summary.excluded_rare, 5u);
}

TEST(GraphBuild, SameInputGivesByteIdenticalFiles) {
  GraphBuildOptions o;
  o.progress = false;
  o.use_embedded_sample = true;
  const std::string a = serialize_graph(build_cooccurrence_graph(o).graph);
  const std::string b = serialize_graph(build_cooccurrence_graph(o).graph);
  EXPECT_EQ(a, b);
  o.seed = 1;
  EXPECT_NE(serialize_graph(build_cooccurrence_graph(o).graph), a) << "the seed changes the split";
}

TEST(GraphBuild, NamesAndCountsOnSeveralThreadsGiveWhatOneThreadGives) {
  // Canonical names worked out on several threads (above 4,096 new names a thread) and rows
  // counted in pieces (sorted and summed on their own, then merged) give the graph, tables and
  // summary of one thread. 12,000 names: each image "<word> on table", "<word> near <word'>".
  std::string json = "[";
  auto word = [](size_t i) {
    std::string w;
    for (size_t k = 0; k < 4; ++k, i /= 26) w += static_cast<char>('a' + i % 26);
    return w;
  };
  for (size_t i = 0; i < 12000; ++i) {
    const std::string w = word(i), v = word((i * 7 + 3) % 12000);
    json += std::string(i ? "," : "") + R"({"image_id": )" + std::to_string(i + 1) + R"(, "relationships": [)" +
            R"({"predicate": "ON", "subject": {"name": ")" + w + R"("}, "object": {"name": "table"}},)" +
            R"({"predicate": "near", "subject": {"name": ")" + w + R"("}, "object": {"name": ")" + v + R"("}}]})";
  }
  const fs::path file = fs::temp_directory_path() / ("gnnav_names_" + std::to_string(::getpid()) + ".json");
  write_file_atomically(file, json + "]");
  GraphBuildOptions o;
  o.progress = false;
  o.vg_files = {file.string()};
  o.predicates = "all";
  o.min_count = 1;
  o.threads = 1;
  const GraphBuildResult one = build_cooccurrence_graph(o);
  o.threads = 3;
  o.rows_per_counting_thread = 1;
  const GraphBuildResult three = build_cooccurrence_graph(o);
  fs::remove(file);
  EXPECT_GT(one.graph.num_nodes(), 8192u);
  EXPECT_EQ(serialize_graph(three.graph), serialize_graph(one.graph));
  EXPECT_EQ(three.categories_tsv, one.categories_tsv);
  EXPECT_EQ(three.predicates_tsv, one.predicates_tsv);
  EXPECT_EQ(three.summary.counted, one.summary.counted);
  EXPECT_EQ(one.summary.counted, 24000u);
  EXPECT_EQ(three.summary.excluded_self_pair, one.summary.excluded_self_pair);
  EXPECT_EQ(three.summary.excluded_predicate, one.summary.excluded_predicate);
  EXPECT_EQ(three.summary.skipped.total(), one.summary.skipped.total());
}

TEST(GraphBuild, HouseholdSampleHasTheExpectedHouseholdEdges) {
  GraphBuildOptions o;
  o.progress = false;
  o.use_embedded_sample = true;
  auto r = build_cooccurrence_graph(o);
  EXPECT_EQ(r.summary.images, 40u);
  for (const auto& [a, b] : std::vector<std::array<std::string, 2>>{
           {"countertop", "knife"}, {"bed", "pillow"}, {"bed", "book"}, {"sink", "faucet"}})
    EXPECT_FALSE(counts(r.graph, a, b).empty()) << a << "-" << b;
  // "couch" and "tv" are aliases in the sample's own alias list.
  EXPECT_FALSE(r.graph.find_category("couch").has_value());
  EXPECT_TRUE(r.graph.find_category("sofa").has_value());
  EXPECT_TRUE(r.graph.find_category("television").has_value());
}

// The support list is a subset of the spatial one: what holds an object also places it.
TEST(Predicates, EverySupportPredicateIsSpatialAndNearIsNotSupport) {
  const std::set<std::string_view> spatial(default_spatial_predicates().begin(), default_spatial_predicates().end());
  const std::set<std::string_view> support(default_support_predicates().begin(), default_support_predicates().end());
  for (std::string_view p : support) EXPECT_TRUE(spatial.count(p)) << p;
  for (std::string_view p : {"on", "in", "sit on", "hang from", "inside"}) EXPECT_TRUE(support.count(p)) << p;
  for (std::string_view p : {"near", "next to", "under", "behind", "in front of"}) EXPECT_FALSE(support.count(p)) << p;
}

}  // namespace
}  // namespace gnnav::dataset
