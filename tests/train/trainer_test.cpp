#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include <Eigen/Dense>

#include "gnnav/common/error.h"
#include "gnnav/common/random.h"
#include "gnnav/dataset/graph_builder.h"
#include "gnnav/dataset/link_split.h"
#include "gnnav/models/model_file.h"
#include "gnnav/train/trainer.h"

namespace gnnav::train {
namespace {

TEST(TrainOptions, ValidateNamesWhatIsOutOfRange) {
  auto error_of = [](const TrainOptions& o) -> std::string {
    try {
      o.validate();
    } catch (const gnnav::Error& e) {
      return e.what();
    }
    return "";
  };
  TrainOptions o;
  EXPECT_EQ(error_of(o), "");
  o.epochs = 0;
  EXPECT_NE(error_of(o).find("epochs"), std::string::npos);
  o = TrainOptions();
  o.adam.lr = 0;
  EXPECT_NE(error_of(o).find("learning rate"), std::string::npos);
  o = TrainOptions();
  o.supervision_ratio = 0.95;
  EXPECT_NE(error_of(o).find("supervision_ratio"), std::string::npos);
}

dataset::CooccurrenceGraph sample_graph(uint64_t seed = 0) {
  dataset::GraphBuildOptions o;
  o.progress = false;
  o.use_embedded_sample = true;
  o.predicates = "all";
  o.seed = seed;
  return dataset::build_cooccurrence_graph(o).graph;
}

TrainOptions quick(int threads) {
  TrainOptions o;
  o.model.features = models::ModelConfig::Features::kLearned;
  o.model.feature_dropout = 0.1f;  // exercise the dropout masks' determinism too
  o.epochs = 25;
  o.threads = threads;
  o.seed = 3;
  return o;
}

TEST(Trainer, SameSeedAndThreadsGiveBitIdenticalWeights) {
  const auto g = sample_graph();
  for (int threads : {1, 2}) {
    const auto a = train_link_predictor(g, nullptr, quick(threads));
    const auto b = train_link_predictor(g, nullptr, quick(threads));
    ASSERT_EQ(a.model.params.values.size(), b.model.params.values.size());
    EXPECT_EQ(0,
              std::memcmp(a.model.params.values.data(), b.model.params.values.data(), a.model.params.values.size() * 4))
        << threads << " threads";
    EXPECT_EQ(models::serialize_model(a.model), models::serialize_model(b.model));
  }
  auto other = quick(2);
  other.seed = 4;
  EXPECT_NE(train_link_predictor(g, nullptr, other).model.params.values,
            train_link_predictor(g, nullptr, quick(2)).model.params.values);
}

TEST(Trainer, TheCpusCacheSizesDoNotChangeTheWeights) {
  // Eigen blocks its products by the cache sizes it reads off the CPU, and a product split at
  // another depth sums in another order: without FixedGemmBlocking, a CPU with a 32 KiB L1 and
  // one with 64 KiB trained other weights from one build (this test fails so without it). The
  // caller's sizes come back afterwards.
  dataset::CooccurrenceGraph g;  // 600 nodes: products over the nodes are 600 deep
  for (int i = 0; i < 600; ++i) g.categories.push_back("n" + std::to_string(1000 + i));
  Rng rng(8);
  for (uint32_t u = 0; u < 600; ++u)
    for (int k = 0; k < 3; ++k) {
      const auto v = static_cast<uint32_t>(rng.below(600));
      if (v > u) g.edges.push_back({u, v});
    }
  std::sort(g.edges.begin(), g.edges.end());
  g.edges.erase(std::unique(g.edges.begin(), g.edges.end()), g.edges.end());
  g.edge_count_begin.assign(g.edges.size() + 1, 0);
  g.build_adjacency();
  g.split = dataset::make_link_split(g, 0.8, 0.1, 0.1, 0);
  auto train_on = [&](std::ptrdiff_t l1, std::ptrdiff_t l2) {
    Eigen::setCpuCacheSizes(l1, l2, 32 * 1024 * 1024);
    auto o = quick(2);
    o.epochs = 5;
    auto values = train_link_predictor(g, nullptr, o).model.params.values;
    EXPECT_EQ(Eigen::l1CacheSize(), l1);
    EXPECT_EQ(Eigen::l2CacheSize(), l2);
    return values;
  };
  const std::ptrdiff_t l1 = Eigen::l1CacheSize(), l2 = Eigen::l2CacheSize(), l3 = Eigen::l3CacheSize();
  const auto small = train_on(32 * 1024, 512 * 1024), large = train_on(64 * 1024, 4 * 1024 * 1024);
  Eigen::setCpuCacheSizes(l1, l2, l3);
  ASSERT_EQ(small.size(), large.size());
  EXPECT_EQ(0, std::memcmp(small.data(), large.data(), small.size() * 4));
}

// Four communities of 15 nodes, 70% of the pairs inside each one linked, none across: the
// structure a link predictor must find.
dataset::CooccurrenceGraph communities() {
  dataset::CooccurrenceGraph g;
  for (int i = 0; i < 60; ++i) g.categories.push_back("n" + std::to_string(100 + i));
  Rng rng(5);
  for (uint32_t u = 0; u < 60; ++u)
    for (uint32_t v = u + 1; v < 60; ++v)
      if (u / 15 == v / 15 && rng.uniform_double() < 0.7) g.edges.push_back({u, v});
  g.edge_count_begin.assign(g.edges.size() + 1, 0);
  g.build_adjacency();
  g.split = dataset::make_link_split(g, 0.8, 0.1, 0.1, 0);
  return g;
}

TEST(Trainer, LearnsCommunityStructure) {
  auto o = quick(2);
  o.epochs = 150;
  const auto r = train_link_predictor(communities(), nullptr, o);
  EXPECT_GT(r.test.auc, 0.9);
  EXPECT_GT(r.test.accuracy, 0.8);
  EXPECT_GT(r.val_auc, 0.6);
  EXPECT_GT(r.log.front().loss, r.log[static_cast<size_t>(r.best_epoch - 1)].loss) << "the loss goes down";
  EXPECT_EQ(r.heuristics.size(), 4u);
}

TEST(Trainer, ADivergingRunStopsWithAClearError) {
  auto o = quick(1);
  o.adam.lr = 1e30;
  try {
    train_link_predictor(sample_graph(), nullptr, o);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("diverged"), std::string::npos) << e.what();
  }
}

TEST(Trainer, GloveFeaturesUseTheVectorsAndReportMissingNames) {
  // A tiny vocabulary of vectors: words of the sample's categories get random vectors.
  Rng rng(1);
  std::vector<std::string> words = {"knife", "countertop", "bed", "pillow", "book", "sink"};
  std::vector<float> v;
  for (size_t i = 0; i < words.size() * 8; ++i) v.push_back(static_cast<float>(rng.uniform_double() - 0.5));
  const auto wv = models::WordVectors::from_rows(8, words, v);
  auto o = quick(1);
  o.model.features = models::ModelConfig::Features::kGlove;
  o.epochs = 5;
  const auto r = train_link_predictor(sample_graph(), &wv, o);
  EXPECT_EQ(r.model.node_features.cols(), 8);
  EXPECT_GT(r.missing_vectors.size(), 10u);
  EXPECT_EQ(std::find(r.missing_vectors.begin(), r.missing_vectors.end(), "knife"), r.missing_vectors.end());
  // Round trip of the model file keeps everything, and a flipped byte is refused.
  const std::string bytes = models::serialize_model(r.model);
  const auto back = models::parse_model(bytes, "m.safetensors");
  EXPECT_EQ(back.params.values, r.model.params.values);
  EXPECT_EQ(back.vocabulary, r.model.vocabulary);
  EXPECT_EQ(back.node_features, r.model.node_features);
  std::string bad = bytes;
  bad[bad.size() - 3] ^= 0x10;
  EXPECT_THROW(models::parse_model(bad, "m.safetensors"), Error);
}

}  // namespace
}  // namespace gnnav::train
