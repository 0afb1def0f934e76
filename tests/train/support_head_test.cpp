// The graded support head: its training lists from a graph's counts (by hand), training that
// ranks a hand-made strongest neighbour first, the runtime's shares (the same softmax as the
// models/ forward pass, summing to 1) and the expected-progress choice of the next area.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <filesystem>
#include <map>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/random.h"
#include "gnnav/dataset/graph_builder.h"
#include "gnnav/models/pair_scores.h"
#include "gnnav/runtime/search_session.h"
#include "gnnav/train/support_targets.h"
#include "gnnav/train/trainer.h"

namespace gnnav::train {
namespace {

namespace fs = std::filesystem;

// Everything rests on the table, except the spork, which VG (here) puts on the shelf. "near" is
// not support, and "table under cup" is the table's relationship, not the cup's.
constexpr const char* kCounts =
    "subject\tpredicate\tobject\tcount\n"
    "cup\ton\ttable\t50\ncup\ton\tcounter\t10\ncup\ton\tshelf\t4\ncup\tnear\tshelf\t90\ntable\tunder\tcup\t30\n"
    "plate\ton\ttable\t60\nplate\ton\tcounter\t8\nplate\tnear\tcup\t20\n"
    "bowl\ton\ttable\t40\nbowl\tin\tcounter\t12\nbowl\ton\tshelf\t4\nbowl\tnear\tplate\t9\n"
    "vase\ton\ttable\t30\nvase\ton\tshelf\t9\nvase\tnear\tlamp\t8\n"
    "lamp\ton\ttable\t25\nlamp\tnear\tshelf\t6\nlamp\tnear\tbed\t12\n"
    "pillow\ton\tbed\t70\npillow\ton\tchair\t9\nbook\ton\tbed\t6\nbook\ton\ttable\t20\nbook\tnear\tlamp\t7\n"
    "spork\ton\tshelf\t40\nspork\ton\ttable\t6\nspork\ton\tcounter\t6\nspork\tnear\tcup\t10\n"
    "chair\tnear\ttable\t30\nchair\tnear\tbed\t5\ncounter\tnear\tshelf\t8\n";

// The graph of kCounts, with the first split seed that keeps the spork's support pairs among the
// training edges (the head learns them; it is not asked to guess them).
dataset::CooccurrenceGraph counts_graph(double train_fraction) {
  const fs::path dir = fs::temp_directory_path() / ("gnnav_support_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_file_atomically(dir / "counts.tsv", kCounts);
  dataset::GraphBuildOptions o;
  o.progress = false;
  o.predicates = "all";
  o.count_files = {(dir / "counts.tsv").string()};
  o.split_train = train_fraction;
  o.split_val = o.split_test = (1.0 - train_fraction) / 2;
  for (o.seed = 0;; ++o.seed) {
    auto g = dataset::build_cooccurrence_graph(o).graph;
    bool kept = true;
    for (const char* f : {"shelf", "table", "counter"}) {
      const uint32_t e = *g.find_edge(*g.find_category("spork"), *g.find_category(f));
      kept = kept && std::binary_search(g.split.train_edges.begin(), g.split.train_edges.end(), e);
    }
    if (kept) {
      fs::remove_all(dir);
      return g;
    }
  }
}

std::vector<uint32_t> every_edge(const dataset::CooccurrenceGraph& g) {
  std::vector<uint32_t> ids(g.num_edges());
  for (uint32_t e = 0; e < ids.size(); ++e) ids[e] = e;
  return ids;
}

// q(f | t) of one list, by category name.
std::map<std::string, float> list_of(const dataset::CooccurrenceGraph& g, const SupportLists& s,
                                     const std::string& subject) {
  std::map<std::string, float> out;
  for (size_t l = 0; l < s.subjects.size(); ++l) {
    if (g.categories[static_cast<size_t>(s.subjects[l])] != subject) continue;
    for (int32_t i = s.lists.begin[l]; i < s.lists.begin[l + 1]; ++i)
      if (s.lists.q[static_cast<size_t>(i)] > 0)
        out[g.categories[static_cast<size_t>(s.candidates[static_cast<size_t>(i)])]] =
            s.lists.q[static_cast<size_t>(i)];
  }
  return out;
}

TEST(SupportTargets, ListsFollowTheSupportPredicatesAndTheirDirection) {
  const auto g = counts_graph(0.8);
  const SupportLists s = support_lists(g, every_edge(g), SupportTargetOptions{});
  // cup: on table 50, on counter 10, on shelf 4 (near shelf 90 is not support; table under cup
  // is the table's): 64 in all.
  const auto cup = list_of(g, s, "cup");
  ASSERT_EQ(cup.size(), 3u);
  EXPECT_FLOAT_EQ(cup.at("table"), 50.0f / 64);
  EXPECT_FLOAT_EQ(cup.at("counter"), 10.0f / 64);
  EXPECT_FLOAT_EQ(cup.at("shelf"), 4.0f / 64);
  // "table under cup" is the table's relationship, and "under" holds nothing up: no list.
  EXPECT_TRUE(list_of(g, s, "table").empty());
  // Lists cover every other category (a small graph), and each sums to 1.
  for (size_t l = 0; l < s.subjects.size(); ++l) {
    EXPECT_EQ(s.lists.begin[l + 1] - s.lists.begin[l], static_cast<int32_t>(g.num_nodes()) - 1);
    double sum = 0;
    for (int32_t i = s.lists.begin[l]; i < s.lists.begin[l + 1]; ++i) sum += s.lists.q[static_cast<size_t>(i)];
    EXPECT_NEAR(sum, 1.0, 1e-5);
    if (g.categories[static_cast<size_t>(s.subjects[l])] == "cup") {
      EXPECT_FLOAT_EQ(s.lists.weight[l], static_cast<float>(std::log1p(64.0)));
    }
  }
  EXPECT_FLOAT_EQ(list_of(g, s, "spork").at("shelf"), 40.0f / 52);
}

// The graph of a predicate-less pair table (AI2-THOR's classes) and a VG triplet table, built in
// a temporary directory named for the test.
dataset::CooccurrenceGraph pair_and_vg_graph(const std::string& test, const std::string& pairs, const std::string& vg) {
  const fs::path dir = fs::temp_directory_path() / ("gnnav_" + test + "_test_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  write_file_atomically(dir / "pairs.tsv", pairs);
  write_file_atomically(dir / "vg.tsv", vg);
  dataset::GraphBuildOptions o;
  o.progress = false;
  o.count_files = {(dir / "pairs.tsv").string(), (dir / "vg.tsv").string()};
  auto g = dataset::build_cooccurrence_graph(o).graph;
  fs::remove_all(dir);
  return g;
}

// Recipe::kHolderAffinity by hand: what holds anything (the support predicates, t on f) times
// how much more f goes with this target than with anything (the pair table's counts). A desk
// that no predicate names holds what the pair table puts into it, on the support counts' scale;
// VG-only categories (cup, plate) are no candidates: the pair table names the things of a home.
TEST(SupportTargets, HolderAffinityListsFollowTheFormulaByHand) {
  const auto g = pair_and_vg_graph("affinity",
                                   "a\tb\tcount\nmug\tcounter\t40\nmug\ttable\t4\nvase\ttable\t30\n"
                                   "lamp\ttable\t20\nbook\tdesk\t12\nmug\tdesk\t4\n",
                                   "subject\tpredicate\tobject\tcount\ncup\ton\ttable\t50\nplate\ton\ttable\t60\n"
                                   "cup\ton\tcounter\t10\nbook\ton\ttable\t20\nlamp\ton\ttable\t25\n"
                                   "vase\ton\ttable\t30\n");
  SupportTargetOptions opt;
  opt.recipe = SupportTargetOptions::Recipe::kHolderAffinity;
  opt.holder_fill = 1.0;
  const double rho = (185.0 + 10.0) / (54.0 + 40.0);  // H over A_in: table and counter
  // H(f), the pair counts with the mug, and f's pair counts with anything.
  const std::map<std::string, std::array<double, 3>> f = {{"table", {185, 4, 54}},     {"counter", {10, 40, 40}},
                                                          {"desk", {rho * 16, 4, 16}}, {"vase", {0, 0, 30}},
                                                          {"lamp", {0, 0, 20}},        {"book", {0, 0, 12}}};
  // H as counted, and tempered (the default model's holder power).
  std::map<double, double> table_share;
  for (const double power : {1.0, 0.65}) {
    opt.holder_power = power;
    const SupportLists s = support_lists(g, every_edge(g), opt);
    std::map<std::string, double> want;
    double z = 0;
    for (const auto& [name, v] : f)
      z += want[name] = std::pow(v[0] + 1, power) *
                        std::pow((v[1] + 0.5) / std::pow(v[2] + 1, opt.affinity_norm), opt.affinity_weight);
    const auto mug = list_of(g, s, "mug");
    ASSERT_EQ(mug.size(), want.size());
    for (const auto& [name, w] : want) EXPECT_NEAR(mug.at(name), w / z, 1e-6) << name << " at power " << power;
    table_share[power] = mug.at("table");
  }
  EXPECT_LT(table_share[0.65], table_share[1.0]);  // tempering takes from the biggest holder
  opt.holder_power = 1.0;
  const SupportLists s = support_lists(g, every_edge(g), opt);
  const auto mug = list_of(g, s, "mug");
  EXPECT_GT(mug.at("desk"), mug.at("vase"));  // the desk holds what the pair table puts on it
  // The cup is a subject by its support counts (the pair table never names it), over the same
  // candidates.
  const auto cup = list_of(g, s, "cup");
  EXPECT_EQ(cup.count("plate"), 0u);
  EXPECT_GT(cup.at("table"), cup.at("counter"));
}

// A holder whose name says it holds the target weighs named_weight times the best other
// candidate (its square root when it names only the target's kind), and is a candidate even
// when its only pair is held out of the training edges.
TEST(SupportTargets, AHolderNamedForTheTargetWeighsNamedWeightTimesTheBestOther) {
  const auto g = pair_and_vg_graph("named",
                                   "a\tb\tcount\ntowel\ttoilet\t30\ntowel\tshelf\t20\ntowel\ttowel holder\t6\n"
                                   "hand towel\ttoilet\t10\nhand towel\tshelf\t8\n",
                                   "subject\tpredicate\tobject\tcount\ncup\ton\tshelf\t50\nbook\ton\ttoilet\t20\n");
  std::vector<uint32_t> edges;  // every edge but the towel holder's
  const uint32_t holder_edge = *g.find_edge(*g.find_category("towel"), *g.find_category("towel holder"));
  for (uint32_t e : every_edge(g))
    if (e != holder_edge) edges.push_back(e);
  SupportTargetOptions opt;
  opt.recipe = SupportTargetOptions::Recipe::kHolderAffinity;
  const auto best_other = [](const std::map<std::string, float>& list) {
    float best = 0;
    for (const auto& [name, q] : list)
      if (name != "towel holder") best = std::max(best, q);
    return best;
  };
  const auto off = list_of(g, support_lists(g, edges, opt), "towel");
  ASSERT_TRUE(off.count("towel holder"));  // a candidate, though its pair is held out
  EXPECT_LT(off.at("towel holder"), best_other(off));
  opt.named_weight = 3;
  const SupportLists s = support_lists(g, edges, opt);
  const auto towel = list_of(g, s, "towel"), hand = list_of(g, s, "hand towel");
  EXPECT_NEAR(towel.at("towel holder") / best_other(towel), 3.0, 1e-4);
  EXPECT_NEAR(hand.at("towel holder") / best_other(hand), std::sqrt(3.0), 1e-4);                  // named for its kind
  EXPECT_NEAR(towel.at("toilet") / towel.at("shelf"), off.at("toilet") / off.at("shelf"), 1e-4);  // the rest as before
}

models::WordVectors random_vectors(const std::vector<std::string>& words) {
  Rng rng(2);
  std::vector<float> v;
  for (size_t i = 0; i < words.size() * 16; ++i) v.push_back(static_cast<float>(rng.uniform_double() - 0.5));
  return models::WordVectors::from_rows(16, words, v);
}

TrainResult train_with_head(const dataset::CooccurrenceGraph& g) {
  TrainOptions o;
  o.model.support_hidden = 16;
  o.epochs = 300;
  o.patience = 300;
  o.heuristics = TrainOptions::Heuristics::kNone;
  o.seed = 1;
  o.keep_last = true;  // this tiny graph's link validation peaks within a few epochs
  static const auto vectors = random_vectors(g.categories);
  return train_link_predictor(g, &vectors, o);
}

TEST(SupportHead, RanksAHandMadeStrongestNeighbourFirst) {
  const auto g = counts_graph(0.8);
  const TrainResult r = train_with_head(g);
  EXPECT_GT(r.support.lists, 5u);
  const auto& m = r.model;
  auto top_for = [&](const std::string& target, const std::vector<std::string>& candidates) {
    std::vector<int32_t> t, c;
    for (const auto& f : candidates) t.push_back(*g.find_category(target)), c.push_back(*g.find_category(f));
    const auto z = models::vocabulary_support_logits(m.params, m.node_features, t, c);
    return candidates[static_cast<size_t>(std::max_element(z.begin(), z.end()) - z.begin())];
  };
  const std::vector<std::string> furniture = {"table", "counter", "shelf", "bed", "chair"};
  EXPECT_EQ(top_for("spork", furniture), "shelf");
  EXPECT_EQ(top_for("cup", furniture), "table");
  EXPECT_EQ(top_for("pillow", furniture), "bed");
}

TEST(SupportHead, RuntimeSharesAreTheSoftmaxOfTheModelsHeadAndOrderTheRanking) {
  const auto g = counts_graph(0.8);
  const TrainResult r = train_with_head(g);
  const auto model = runtime::RuntimeModel::from_bytes(models::serialize_model(r.model), "support-head-test");
  runtime::SceneGraph scene;
  std::vector<int> candidates;
  float x = 0;
  for (const char* f : {"table", "counter", "shelf", "bed"}) {
    runtime::SceneObject o;
    o.label = f;
    o.category = *model.category(f);
    o.position = {x, 0.5f, 0};
    x += 3;
    o.stationary = true;
    candidates.push_back(scene.add(o));
  }
  runtime::LinkPredictor p(model);
  const int32_t spork = *model.category("spork");
  const auto ranked = p.rank(scene, spork, candidates);
  ASSERT_EQ(ranked.size(), 4u);
  EXPECT_EQ(scene.object(ranked[0].object).label, "shelf");
  std::vector<int32_t> t(4, spork), c;
  for (int id : candidates) c.push_back(scene.object(id).category);
  const auto z = models::vocabulary_support_logits(r.model.params, r.model.node_features, t, c);
  double norm = 0, sum = 0;
  for (double v : z) norm += std::exp(v);
  for (const auto& rk : ranked) {
    sum += rk.share;
    EXPECT_NEAR(rk.share, std::exp(z[static_cast<size_t>(rk.object)]) / norm, 1e-5);
  }
  EXPECT_NEAR(sum, 1.0, 1e-9);
  for (size_t i = 1; i < ranked.size(); ++i) EXPECT_GE(ranked[i - 1].share, ranked[i].share);

  // Expected progress per step: when the likeliest area is far and the second is next to the
  // robot, share / (cost + look_cost) sends the robot to the near one first; with equal costs,
  // to the likeliest.
  runtime::SearchOptions so;
  so.look_cost = 1;
  const int best = ranked[0].object, second = ranked[1].object;
  std::vector<double> cost(4, 1e9);
  cost[static_cast<size_t>(second)] = 1;
  cost[static_cast<size_t>(best)] = 4 * ranked[0].share / ranked[1].share;  // best / (cost + 1) < second / 2
  runtime::SearchSession near_second(model, scene, spork, so);
  EXPECT_EQ(near_second.next_area(cost)->object, second);
  runtime::SearchSession all_near(model, scene, spork, so);
  EXPECT_EQ(all_near.next_area({1, 1, 1, 1})->object, best);
  so.look_cost = 0;
  EXPECT_THROW(runtime::SearchSession(model, scene, spork, so), gnnav::Error);
}

}  // namespace
}  // namespace gnnav::train
