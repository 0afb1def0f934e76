#include "gnnav/runtime/label_mapper.h"

#include <gtest/gtest.h>

#include <cstdio>

#include "gnnav/common/error.h"
#include "gnnav/common/random.h"

namespace gnnav::runtime {
namespace {

// A model whose vocabulary is a few VG-style categories and whose GloVe features come from a
// tiny word-vector table built here (so the test needs no data files but WordNet's).
struct Fixture {
  models::WordVectors vectors;
  RuntimeModel model;
};

Fixture make() {
  const std::vector<std::string> words = {"countertop", "knife",      "butter", "stove",  "burner", "sink",
                                          "basin",      "television", "tv",     "plant",  "house",  "garbage",
                                          "can",        "trash",      "bin",    "dining", "table",  "sofa"};
  // Related words share a direction: (butter, knife), (stove, burner), (sink, basin),
  // (television, tv), (house, plant), (garbage, can, trash, bin), (dining, table), sofa.
  const std::vector<int> group = {0, 1, 1, 2, 2, 3, 3, 4, 4, 5, 5, 6, 6, 6, 6, 7, 7, 8};
  Rng rng(2);
  std::vector<float> v;
  for (size_t w = 0; w < words.size(); ++w)
    for (int k = 0; k < 9; ++k) v.push_back((k == group[w] ? 1.0f : 0.0f) + 0.05f * (rng.uniform_float() - 0.5f));
  models::WordVectors wv = models::WordVectors::from_rows(9, words, v);
  models::ModelConfig c;
  c.glove_dim = 9;
  models::ModelFile m(c);
  m.vocabulary = {"countertop", "knife", "sink", "stove", "table", "television", "trash can"};
  m.node_features = wv.features(m.vocabulary, nullptr);
  return {std::move(wv), RuntimeModel::from_bytes(models::serialize_model(m), "labels-test")};
}

TEST(LabelMapper, ExactNormalisedNearestOrUnmappedWithoutWordNet) {
  const Fixture f = make();
  LabelMapperOptions no_wordnet;
  no_wordnet.wordnet = false;
  no_wordnet.min_similarity = 0.5;
  LabelMapper mapper(f.model, &f.vectors, no_wordnet);
  auto check = [&](const char* label, const char* category, LabelMapping::How how) {
    const LabelMapping m = mapper.map(label);
    EXPECT_EQ(m.how, how) << label << " -> " << m.category_name << " via " << mapping_name(m.how);
    if (category != nullptr)
      EXPECT_EQ(m.category_name, category) << label;
    else
      EXPECT_EQ(m.category, -1) << label;
  };
  check("knife", "knife", LabelMapping::How::kExact);
  check("CounterTop", "countertop", LabelMapping::How::kNormalized);  // camelCase split, joined compound
  check("Knives", "knife", LabelMapping::How::kNormalized);           // singular
  check("ButterKnife", "knife", LabelMapping::How::kNearest);         // zero-shot: the nearest category
  check("StoveBurner", "stove", LabelMapping::How::kNearest);
  check("SinkBasin", "sink", LabelMapping::How::kNearest);
  check("GarbageCan", "trash can", LabelMapping::How::kNearest);
  check("dining table", "table", LabelMapping::How::kNearest);
  check("HousePlant", nullptr, LabelMapping::How::kUnmapped);  // nothing like it in the vocabulary
  check("zzqx", nullptr, LabelMapping::How::kUnmapped);
  check("", nullptr, LabelMapping::How::kUnmapped);
  // butter and knife share a direction here, so their mean is close to knife.
  EXPECT_GT(mapper.map("ButterKnife").similarity, 0.9);
  EXPECT_EQ(mapper.map("CounterTop").normalized, "countertop");
}

TEST(LabelMapper, AliasesAndNoVectors) {
  const Fixture f = make();
  const std::string path = ::testing::TempDir() + "/aliases.txt";
  {
    FILE* fp = std::fopen(path.c_str(), "w");
    std::fputs("television,tv,telly\n", fp);
    std::fclose(fp);
  }
  LabelMapperOptions o;
  o.alias_files = {path};
  o.wordnet = false;
  LabelMapper with_aliases(f.model, nullptr, o);
  EXPECT_EQ(with_aliases.map("TV").category_name, "television");
  EXPECT_EQ(with_aliases.map("TV").how, LabelMapping::How::kNormalized);
  EXPECT_EQ(with_aliases.map("ButterKnife").how, LabelMapping::How::kUnmapped) << "no vectors, no zero-shot step";
  o.alias_files = {"/no/such/aliases.txt"};
  EXPECT_THROW(LabelMapper(f.model, nullptr, o), Error);
}

// The open vocabulary: WordNet's kinds and relatives, then a phrase's head noun, before the
// vectors; and what neither WordNet nor the vectors know stays unmapped.
TEST(LabelMapper, WordNetKindsRelativesAndHeads) {
  const Fixture f = make();
  const LabelMapper mapper(f.model, &f.vectors);
  const LabelMapping butter = mapper.map("ButterKnife");
  EXPECT_EQ(butter.category_name, "knife");
  EXPECT_EQ(butter.how, LabelMapping::How::kWordNet);
  EXPECT_EQ(butter.rule, "kind of, 2 steps");  // butter knife -> table knife -> knife
  // A relative is a target's stand-in only: detections map by kinds, heads and vectors.
  EXPECT_EQ(mapper.map("scissors").how, LabelMapping::How::kUnmapped);
  const LabelMapping scissors = mapper.map_target("scissors");  // no kind of knife: both are edge tools
  EXPECT_EQ(scissors.category_name, "knife");
  EXPECT_EQ(scissors.how, LabelMapping::How::kWordNet);
  EXPECT_NE(scissors.rule.find("relative via edge_tool"), std::string::npos) << scissors.rule;
  const LabelMapping big = mapper.map_target("big scissors");  // a phrase WordNet lacks: by its head noun
  EXPECT_EQ(big.category_name, "knife");
  EXPECT_EQ(big.how, LabelMapping::How::kHead);
  EXPECT_EQ(big.rule.rfind("head \"scissors\": wordnet, relative via", 0), 0u) << big.rule;
  EXPECT_EQ(mapper.map_target("zzqx").how, LabelMapping::How::kUnmapped);
  EXPECT_EQ(mapper.map_target("").how, LabelMapping::How::kUnmapped);
  // Without vectors WordNet still maps (the fewest steps); the vocabulary's own names still win.
  const LabelMapper plain(f.model, nullptr);
  EXPECT_EQ(plain.map_target("scissors").category_name, "knife");
  EXPECT_EQ(plain.map("Knives").how, LabelMapping::How::kNormalized);
}

}  // namespace
}  // namespace gnnav::runtime
