// The search loop on a model trained here on a graph where the answer is known: knives live
// next to countertops, pillows next to beds.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <set>
#include <stdexcept>
#include <thread>

#include "gnnav/common/error.h"
#include "gnnav/common/random.h"
#include "gnnav/dataset/link_split.h"
#include "gnnav/runtime/search_session.h"
#include "gnnav/train/trainer.h"

namespace gnnav::runtime {
namespace {

// A household graph: each small object is linked to its own piece of furniture and to the
// other small objects of that room, never across rooms.
const RuntimeModel& model() {
  static const RuntimeModel m = [] {
    dataset::CooccurrenceGraph g;
    g.categories = {"apple", "bed",  "blanket", "book",   "bowl",       "countertop",
                    "cup",   "fork", "knife",   "lamp",   "nightstand", "pillow",
                    "plate", "sink", "soap",    "toilet", "toothbrush", "towel"};  // sorted: find_category searches
    auto id = [&](const char* n) {
      const auto c = g.find_category(n);
      if (!c) throw std::logic_error(std::string("the test graph lacks ") + n);
      return static_cast<uint32_t>(*c);
    };
    const std::vector<std::vector<const char*>> rooms = {
        {"countertop", "knife", "fork", "plate", "bowl", "cup", "apple"},
        {"bed", "pillow", "blanket", "book", "lamp", "nightstand"},
        {"sink", "soap", "towel", "toothbrush", "toilet"}};
    std::set<std::array<uint32_t, 2>> e;
    for (const auto& r : rooms)
      for (size_t i = 0; i < r.size(); ++i)
        for (size_t j = i + 1; j < r.size(); ++j)
          e.insert({std::min(id(r[i]), id(r[j])), std::max(id(r[i]), id(r[j]))});
    g.edges.assign(e.begin(), e.end());
    g.edge_count_begin.assign(g.edges.size() + 1, 0);
    g.build_adjacency();
    // The pairs the tests ask about must be training edges: take the first split seed that
    // leaves them there (the model learns them, it is not asked to guess them).
    const std::vector<std::array<uint32_t, 2>> asked = {
        {std::min(id("knife"), id("countertop")), std::max(id("knife"), id("countertop"))},
        {std::min(id("pillow"), id("bed")), std::max(id("pillow"), id("bed"))},
        {std::min(id("soap"), id("sink")), std::max(id("soap"), id("sink"))},
        {std::min(id("toothbrush"), id("sink")), std::max(id("toothbrush"), id("sink"))}};
    for (uint64_t seed = 0;; ++seed) {
      g.split = dataset::make_link_split(g, 0.7, 0.2, 0.1, seed);
      bool all = true;
      for (const auto& pr : asked) {
        const uint32_t edge = *g.find_edge(pr[0], pr[1]);
        all = all && std::binary_search(g.split.train_edges.begin(), g.split.train_edges.end(), edge);
      }
      if (all) break;
    }
    // Word vectors in which each room's words share a direction (plus noise), the way GloVe puts
    // "knife" near "countertop": features the model can generalise from to a target that is
    // joined to nothing in the scene.
    Rng rng(3);
    std::vector<float> values;
    for (const auto& name : g.categories) {
      size_t room_of = 0;
      for (size_t r = 0; r < rooms.size(); ++r)
        for (const char* n : rooms[r])
          if (name == n) room_of = r;
      for (size_t k = 0; k < 12; ++k)
        values.push_back((k / 4 == room_of ? 1.0f : 0.0f) + 0.3f * (rng.uniform_float() - 0.5f));
    }
    static const models::WordVectors vectors = models::WordVectors::from_rows(12, g.categories, values);
    train::TrainOptions o;
    o.model.features = models::ModelConfig::Features::kGlove;
    o.epochs = 150;
    o.patience = 150;
    o.heuristics = train::TrainOptions::Heuristics::kNone;
    // Targets held out of message passing, as the runtime asks about a target joined to nothing.
    o.supervision_ratio = 0.5;
    auto r = train::train_link_predictor(g, &vectors, o);
    return RuntimeModel::from_bytes(models::serialize_model(r.model), "trained-in-test");
  }();
  return m;
}

int32_t cat(const char* name) { return *model().category(name); }

SceneGraph room() {
  SceneGraph s;
  auto add = [&](const char* label, float x, float y) {
    SceneObject o;
    o.label = label;
    o.category = cat(label);
    o.position = {x, y, 0.8f};
    o.stationary = true;
    return s.add(o);
  };
  add("bed", 0, 0);
  add("countertop", 5, 0);
  add("sink", 0, 5);
  add("nightstand", 0.6f, 0.2f);
  // Small things seen before the search, next to their furniture: context for the messages.
  auto context = [&](const char* label, float x, float y) {
    SceneObject o;
    o.label = label;
    o.category = cat(label);
    o.position = {x, y, 0.9f};
    s.add(o);
  };
  context("towel", 0.3f, 5.2f);
  context("plate", 5.2f, 0.3f);
  context("blanket", 0.2f, -0.3f);
  return s;
}

TEST(SceneGraph, JoinsCloseObjectsAndReceptacles) {
  SceneGraph s;
  SceneObject a{"bed", 1, {0, 0, 0}, std::nullopt, true, -1, {}, {}},
      b{"pillow", 2, {0.5f, 0, 0}, std::nullopt, false, -1, {}, {}},
      c{"book", 3, {3, 0, 0}, std::nullopt, false, 0, {}, {}};
  s.add(a);
  s.add(b);
  s.add(c);
  EXPECT_EQ(s.edges(), (std::vector<std::array<int, 2>>{{0, 1}, {0, 2}}));
  SceneObject bad = a;
  bad.position.x() = std::nanf("");
  EXPECT_THROW(s.add(bad), Error);
}

TEST(LinkPredictor, RanksTheRightFurnitureFirst) {
  LinkPredictor p(model());
  const SceneGraph s = room();
  for (const auto& [target, best] : std::vector<std::pair<const char*, const char*>>{
           {"knife", "countertop"}, {"pillow", "bed"}, {"toothbrush", "sink"}}) {
    const auto r = p.rank(s, cat(target), {0, 1, 2});
    ASSERT_EQ(r.size(), 3u);
    EXPECT_EQ(s.object(r[0].object).label, best) << target;
    EXPECT_GT(r[0].probability, r[2].probability);
    for (const auto& x : r) EXPECT_TRUE(x.probability >= 0 && x.probability <= 1);
  }
  // The bed's explanation names its neighbours (the nightstand and the blanket).
  const auto r = p.rank(s, cat("pillow"), {0});
  ASSERT_EQ(r[0].because.size(), 2u);
  for (const auto& [id, w] : r[0].because) {
    EXPECT_TRUE(s.object(id).label == "nightstand" || s.object(id).label == "blanket") << s.object(id).label;
    EXPECT_GT(w, 0.0);
    EXPECT_LT(w, 1.0);
  }
  EXPECT_THROW(p.rank(s, 999, {0}), Error);
}

TEST(LinkPredictor, PredictorsShareTheModelsCategoryTables) {
  // The tables are computed once per model (and its copies), from any thread, and a predictor
  // made after another ranks as a fresh one did.
  const RuntimeModel copy = model();
  std::vector<std::shared_ptr<const RuntimeModel::CategoryTables>> seen(4);
  std::vector<std::thread> threads;
  for (size_t t = 0; t < seen.size(); ++t) threads.emplace_back([&, t] { seen[t] = copy.category_tables(); });
  for (auto& t : threads) t.join();
  for (const auto& s : seen) EXPECT_EQ(s.get(), seen[0].get());
  EXPECT_EQ(model().category_tables().get(), seen[0].get());
  const auto vocab = static_cast<Eigen::Index>(model().vocabulary().size());
  EXPECT_EQ(seen[0]->projection.rows(), vocab);
  EXPECT_EQ(seen[0]->alone.rows(), vocab);
  LinkPredictor first(copy), second(copy);
  const SceneGraph s = room();
  const auto a = first.rank(s, cat("knife"), {0, 1, 2}), b = second.rank(s, cat("knife"), {0, 1, 2});
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].object, b[i].object);
    EXPECT_EQ(a[i].logit, b[i].logit);
  }
}

TEST(LinkPredictor, PaddedQueriesEqualThePlainForwardPass) {
  // The predictor pads its graph, gathers the cached first-layer projection and restricts the
  // last layer to scored nodes. Its logits must be those of models::encode on the plain scene
  // graph, query after query as the scene grows (and crosses capacities).
  const auto& file = model().file();
  const auto& config = file.params.config;
  Rng rng(5);
  SceneGraph s;
  LinkPredictor p(model());
  const int32_t vocab = static_cast<int32_t>(file.vocabulary.size());
  for (int step = 0; step < 60; ++step) {
    SceneObject o;
    o.label = "o" + std::to_string(step);
    o.category = step % 7 == 3 ? -1 : static_cast<int32_t>(rng.below(static_cast<uint64_t>(vocab)));
    o.position = {static_cast<float>(rng.uniform_double() * 4), 0.5f, static_cast<float>(rng.uniform_double() * 4)};
    o.stationary = step % 2 == 0;
    s.add(o);
    std::vector<int> candidates;
    for (int id = 0; id < s.size(); ++id)
      if (s.object(id).stationary) candidates.push_back(id);
    const int32_t target = static_cast<int32_t>(rng.below(static_cast<uint64_t>(vocab)));
    const auto ranked = p.rank(s, target, candidates);

    // The reference: nodes are the mapped objects, then the target; no padding, no cache.
    std::vector<int> node_of(static_cast<size_t>(s.size()), -1);
    std::vector<int32_t> cats;
    for (int id = 0; id < s.size(); ++id)
      if (s.object(id).category >= 0) {
        node_of[static_cast<size_t>(id)] = static_cast<int>(cats.size());
        cats.push_back(s.object(id).category);
      }
    const int target_node = static_cast<int>(cats.size());
    cats.push_back(target);
    std::vector<std::array<uint32_t, 2>> edges;
    for (const auto& [a, b] : s.edges())
      if (node_of[static_cast<size_t>(a)] >= 0 && node_of[static_cast<size_t>(b)] >= 0)
        edges.push_back({static_cast<uint32_t>(node_of[static_cast<size_t>(a)]),
                         static_cast<uint32_t>(node_of[static_cast<size_t>(b)])});
    const auto mg = models::MessageGraph::from_undirected(static_cast<int32_t>(cats.size()), edges, config.self_loops);
    models::Matrix<float> x(static_cast<Eigen::Index>(cats.size()), config.input_dim());
    models::PlainContext<float> ctx;
    auto pv = models::bind_parameters(ctx, file.params);
    const int glove_cols = config.uses_glove() ? static_cast<int>(file.node_features.cols()) : 0;
    for (size_t i = 0; i < cats.size(); ++i) {
      if (config.uses_glove()) x.row(static_cast<Eigen::Index>(i)).head(glove_cols) = file.node_features.row(cats[i]);
      if (config.uses_learned())
        x.row(static_cast<Eigen::Index>(i)).tail(config.learned_dim) = file.params.tensor("embedding").row(cats[i]);
    }
    std::vector<std::array<int32_t, 2>> pairs;
    for (const auto& r : ranked) pairs.push_back({target_node, node_of[static_cast<size_t>(r.object)]});
    const auto& z =
        ctx.value(models::score_pairs(ctx, config, pv, models::encode(ctx, config, pv, ctx.constant(x), mg), pairs));
    for (size_t i = 0; i < ranked.size(); ++i)
      ASSERT_NEAR(ranked[i].logit, z(static_cast<Eigen::Index>(i), 0), 1e-4) << "step " << step << " candidate " << i;
  }
}

// A random scene of `n` objects in a 4 m x 4 m room (every seventh without a category).
SceneGraph random_scene(int n, Rng& rng) {
  const auto vocab = static_cast<uint64_t>(model().vocabulary().size());
  SceneGraph s;
  for (int i = 0; i < n; ++i) {
    SceneObject o;
    o.label = "o" + std::to_string(i);
    o.category = i % 7 == 3 ? -1 : static_cast<int32_t>(rng.below(vocab));
    o.position = {static_cast<float>(rng.uniform_double() * 4), 0.5f, static_cast<float>(rng.uniform_double() * 4)};
    o.stationary = i % 2 == 0;
    s.add(o);
  }
  return s;
}

std::vector<int> stationary_of(const SceneGraph& s) {
  std::vector<int> ids;
  for (int id = 0; id < s.size(); ++id)
    if (s.object(id).stationary) ids.push_back(id);
  return ids;
}

// What a predictor that has seen nothing before says: the whole scene encoded at once.
void expect_as_fresh(LinkPredictor& p, const SceneGraph& s, int32_t target, const std::string& where) {
  const auto got = p.rank(s, target, stationary_of(s));
  const auto want = LinkPredictor(model()).rank(s, target, stationary_of(s));
  ASSERT_EQ(got.size(), want.size()) << where;
  for (size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].object, want[i].object) << where << ", rank " << i;
    EXPECT_NEAR(got[i].logit, want[i].logit, 1e-5) << where << ", rank " << i;
    EXPECT_NEAR(got[i].share, want[i].share, 1e-6) << where << ", rank " << i;
    ASSERT_EQ(got[i].because.size(), want[i].because.size()) << where << ", rank " << i;
    for (size_t k = 0; k < got[i].because.size(); ++k) EXPECT_EQ(got[i].because[k].object, want[i].because[k].object);
  }
}

TEST(LinkPredictor, IncrementalQueriesEqualAFreshEncoding) {
  // A query encodes again only the nodes within reach of what changed, starting from the last
  // scene it saw, from the kept known objects, or from nothing. Each start must give what a
  // predictor that encodes the whole scene gives.
  Rng rng(11);
  const SceneGraph known = random_scene(40, rng);
  LinkPredictor p(model());
  p.keep_known(known);
  auto detect = [&](SceneGraph& s, int k) {
    SceneObject o;
    o.label = "seen" + std::to_string(k);
    o.category = static_cast<int32_t>(rng.below(static_cast<uint64_t>(model().vocabulary().size())));
    o.position = {static_cast<float>(rng.uniform_double() * 4), 0.5f, static_cast<float>(rng.uniform_double() * 4)};
    o.stationary = k % 3 == 0;
    o.parent = k % 4 == 0 ? 0 : -1;
    s.add(o);
  };
  for (int search = 0; search < 3; ++search) {  // three searches in the same home, one target each
    SceneGraph s = known;
    const auto target = static_cast<int32_t>(search);
    for (int k = 0; k < 8; ++k) {
      detect(s, k);
      expect_as_fresh(p, s, target, "search " + std::to_string(search) + ", detection " + std::to_string(k));
    }
  }
  // A node that changed while it was not a candidate must be encoded again when it becomes one.
  {
    SceneGraph s = known;
    std::vector<int> few = {0, 2};
    p.rank(s, 0, few);
    for (int k = 0; k < 6; ++k) detect(s, 100 + k);
    p.rank(s, 0, few);
    expect_as_fresh(p, s, 0, "a node that changed while not read");
  }
  // Another home of the same size, and the first home's known objects with one moved: nothing
  // kept applies, and the moved object must not be taken for the old one.
  expect_as_fresh(p, random_scene(40, rng), 1, "another home");
  SceneGraph moved;
  for (int id = 0; id < known.size(); ++id) {
    SceneObject o = known.object(id);
    if (id == 5) o.position.x() += 2.0f;
    moved.add(o);
  }
  EXPECT_NE(moved.fingerprint(), known.fingerprint());
  EXPECT_EQ(moved.fingerprint(5), known.fingerprint(5));
  expect_as_fresh(p, moved, 2, "a moved object");
}

TEST(SearchSession, VisitsTheBestAreaFirstAndStopsWhenFound) {
  SearchSession session(model(), room(), cat("knife"));
  auto first = session.next_area();
  ASSERT_TRUE(first.has_value());
  EXPECT_EQ(session.scene().object(first->object).label, "countertop");
  session.record_steps(12);
  Detection knife{"knife", cat("knife"), {5.2f, 0.1f, 0.9f}, false, first->object};
  EXPECT_TRUE(session.observe({knife}));
  EXPECT_TRUE(session.found());
  EXPECT_FALSE(session.next_area().has_value());
  EXPECT_EQ(session.visited().size(), 1u);
}

TEST(SearchSession, RefusesOptionsOutOfRange) {
  auto error_of = [&](SearchOptions o) -> std::string {
    try {
      SearchSession(model(), room(), cat("soap"), o);
    } catch (const gnnav::Error& e) {
      return e.what();
    }
    return "";
  };
  EXPECT_NE(error_of({0, 0}).find("max_steps"), std::string::npos);
  EXPECT_NE(error_of({100, -1}).find("max_areas"), std::string::npos);
  EXPECT_NE(error_of({100, 0, -2.0}).find("look_cost"), std::string::npos);
  EXPECT_EQ(error_of({100, 0, 4.0}), "");
}

TEST(SearchSession, MovesOnWhenTheAreaIsEmptyAndRespectsTheBudget) {
  SearchSession session(model(), room(), cat("soap"), {/*max_steps=*/30, 0});
  std::vector<int> order;
  while (auto a = session.next_area()) {
    order.push_back(a->object);
    session.record_steps(10);
    session.observe({});
  }
  EXPECT_EQ(order.size(), 3u) << "30 steps, 10 per area";
  EXPECT_EQ(session.scene().object(order[0]).label, "sink");
  EXPECT_FALSE(session.found());
  // A new piece of furniture seen on the way becomes a candidate.
  SearchSession s2(model(), room(), cat("apple"));
  s2.observe({Detection{"countertop", cat("countertop"), {9, 9, 0.8f}, true, -1}});
  int areas = 0;
  while (s2.next_area()) ++areas;
  EXPECT_EQ(areas, 5) << "the 4 known pieces of furniture and the new countertop";
}

TEST(SearchSession, RanksByTheHomesMemoryAndRecordsWhatItSaw) {
  const SceneGraph home = room();
  HomeMemory memory(home_fingerprint(home));
  SearchSession plain(model(), home, cat("knife")), with(model(), home, cat("knife"));
  with.use_memory(memory, "knife", 3.0);
  const auto a = plain.next_area(), b = with.next_area();
  ASSERT_TRUE(a && b);
  EXPECT_EQ(a->object, b->object) << "an empty memory ranks as no memory";
  EXPECT_EQ(a->share, b->share);
  EXPECT_EQ(home.object(a->object).label, "countertop");
  // In this home the knife has been found by the sink on the last two days.
  const std::string sink = place_key(home.object(2));
  memory.add({"knife", sink, 1.0, MemoryKind::kFound});
  memory.add({"knife", sink, 2.0, MemoryKind::kFound});
  SearchSession again(model(), home, cat("knife"));
  again.use_memory(memory, "knife", 3.0);
  const auto c = again.next_area();
  ASSERT_TRUE(c);
  EXPECT_EQ(home.object(c->object).label, "sink");
  // It is not there today; a towel is. The search records the towel and the knife's absence.
  again.observe({Detection{"towel", cat("towel"), {0.1f, 5.1f, 0.9f}, false, -1}});
  const auto recs = again.memory_records();
  ASSERT_EQ(recs.size(), 2u);
  EXPECT_EQ(recs[0].label, "towel");
  EXPECT_EQ(recs[0].kind, MemoryKind::kFound);
  EXPECT_EQ(recs[1].label, "knife");
  EXPECT_EQ(recs[1].place, sink);
  EXPECT_EQ(recs[1].kind, MemoryKind::kMissed);
  EXPECT_TRUE(plain.memory_records().empty());
}

}  // namespace
}  // namespace gnnav::runtime
