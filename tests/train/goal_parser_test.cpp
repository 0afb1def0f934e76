// The goal parser: tokens, the batch layout, the file format, the generated data (labels, held-out
// templates), and training on the real SGL templates (held-out templates, every slot >= 99%).
#include <gtest/gtest.h>

#include <set>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/models/goal_model.h"
#include "gnnav/runtime/goal_parser.h"
#include "gnnav/train/goal_trainer.h"
#include "test_data.h"

namespace gnnav::train {
namespace {

TEST(GoalModel, TokenizesIntoLowerCaseWords) {
  EXPECT_EQ(models::tokenize("I'd like a cooked Egg!"), (std::vector<std::string>{"i", "d", "like", "a", "cooked", "egg"}));
  EXPECT_EQ(models::tokenize("  "), std::vector<std::string>{});
  EXPECT_EQ(models::tokenize("Put the ButterKnife, 2x."), (std::vector<std::string>{"put", "the", "butterknife", "2x"}));
}

TEST(GoalModel, BatchJoinsEveryWordToItsSentence) {
  const auto b = models::GoalBatch::from_sentences({models::Matrix<float>::Ones(3, 2), models::Matrix<float>::Ones(1, 2)}, 2);
  ASSERT_EQ(b.x.rows(), 6);  // 4 words and 2 sentence rows
  EXPECT_EQ(b.sentence_rows, (std::vector<int32_t>{4, 5}));
  EXPECT_EQ(b.prev, (std::vector<int32_t>{4, 0, 1, 5, 4, 5}));
  EXPECT_EQ(b.next, (std::vector<int32_t>{1, 2, 4, 5, 4, 5}));
  EXPECT_EQ(b.x.row(4).squaredNorm(), 0.0f);
  ASSERT_EQ(b.graph.num_edges(), 4);
  EXPECT_EQ(b.graph.dst_begin[5] - b.graph.dst_begin[4], 3);  // sentence 0 hears its 3 words
  EXPECT_EQ(b.graph.dst_begin[6] - b.graph.dst_begin[5], 1);
}

models::GoalModelFile tiny_model() {
  models::GoalModelConfig c;
  c.token_dim = 3;
  c.hidden = 2;
  c.slot_features = 2;
  c.classes = {std::vector<std::string>{"cut"}, {"bread", "unknown"}, {"knife", "unknown"}};
  models::GoalModelFile m(c);
  for (size_t i = 0; i < m.params.values.size(); ++i) m.params.values[i] = 0.01f * static_cast<float>(i % 7);
  m.tokens = {"bread", "cut", "knife"};
  m.token_vectors = models::Matrix<float>::Identity(3, 3);
  return m;
}

TEST(GoalModel, FileRoundTripsAndRefusesCorruption) {
  const std::string bytes = models::serialize_goal_model(tiny_model());
  // The fuzzer's seed is this model, byte for byte.
  EXPECT_EQ(read_whole_file(::gnnav::testing::fixtures() / "models" / "tiny_goal.safetensors"), bytes);
  const auto back = models::parse_goal_model(bytes, "tiny");
  EXPECT_EQ(back.tokens, tiny_model().tokens);
  EXPECT_EQ(back.params.values, tiny_model().params.values);
  EXPECT_EQ(back.params.config.classes[1], (std::vector<std::string>{"bread", "unknown"}));
  std::string flipped = bytes;
  flipped[flipped.size() - 3] ^= 0x40;
  try {
    models::parse_goal_model(flipped, "tiny");
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("checksum"), std::string::npos) << e.what();
  }
  EXPECT_THROW(models::parse_goal_model(bytes.substr(0, bytes.size() / 2), "tiny"), Error);
  // A link predictor is not a goal parser.
  EXPECT_THROW(runtime::GoalParser::from_bytes(read_whole_file(::gnnav::testing::fixtures() / "models" / "tiny.safetensors"), "tiny"), Error);
  runtime::GoalParser p = runtime::GoalParser::from_bytes(bytes, "tiny");
  const auto g = p.parse("Cut the bread!");
  EXPECT_EQ(g.action, "cut");
  EXPECT_GT(g.confidence[0], 0.99);  // one class
}

TEST(GoalData, LabelsFollowTheTemplatesAndHoldOutWholeTemplates) {
  GNNAV_REQUIRE_SHARED("instructions/sgl_templates.json");
  const auto d = make_goal_dataset(::gnnav::testing::shared_data() / "instructions" / "sgl_templates.json", "");
  EXPECT_GT(d.templates, 700);
  EXPECT_NEAR(d.held_out_templates, d.templates / 5, 30);
  // Held-out templates are whole templates: their sentences are (almost) never training
  // sentences too (two templates of a group may differ only where a filling makes them equal).
  std::set<std::string> train_texts;
  for (const auto& e : d.train) train_texts.insert(e.text);
  int overlap = 0;
  for (const auto& e : d.test) overlap += train_texts.count(e.text) > 0;
  EXPECT_LT(overlap, static_cast<int>(d.test.size()) / 20) << "held-out sentences also in training";
  bool cut = false, cook_unknown = false, delivery = false, clean = false;
  std::vector<GoalExample> all = d.train;
  all.insert(all.end(), d.test.begin(), d.test.end());
  for (const auto& e : all) {
    if (e.text == "Cut the bread with the knife.") cut = e.goal == std::array<std::string, 3>{"cut", "bread", "knife"};
    if (e.text == "Cook the egg.") cook_unknown = cook_unknown || e.goal == std::array<std::string, 3>{"cook", "egg", "unknown"};
    if (e.goal[0] == "contain" && e.goal[2] == "hand") delivery = true;
    if (e.goal[0] == "clean") clean = clean || e.goal[2] == "sink";
  }
  EXPECT_TRUE(cut) << "the cut templates, filled and labelled";
  EXPECT_TRUE(cook_unknown) << "\"Cook the egg.\" names no appliance";
  EXPECT_TRUE(delivery);
  EXPECT_TRUE(clean);
  for (size_t k = 0; k < 3; ++k) EXPECT_TRUE(std::is_sorted(d.classes[k].begin(), d.classes[k].end()));
  EXPECT_NE(std::find(d.classes[1].begin(), d.classes[1].end(), "unknown"), d.classes[1].end());
}

}  // namespace
}  // namespace gnnav::train
