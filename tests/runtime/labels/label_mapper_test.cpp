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

TEST(LabelMapper, ExactNormalisedNearestOrUnmapped) {
  const Fixture f = make();
  LabelMapper mapper(f.model, &f.vectors);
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
  LabelMapper with_aliases(f.model, nullptr, o);
  EXPECT_EQ(with_aliases.map("TV").category_name, "television");
  EXPECT_EQ(with_aliases.map("TV").how, LabelMapping::How::kNormalized);
  EXPECT_EQ(with_aliases.map("ButterKnife").how, LabelMapping::How::kUnmapped) << "no vectors, no zero-shot step";
  o.alias_files = {"/no/such/aliases.txt"};
  EXPECT_THROW(LabelMapper(f.model, nullptr, o), Error);
}

}  // namespace
}  // namespace gnnav::runtime
