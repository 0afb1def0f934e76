// The goal parser: tokens, the batch layout, the file format, the generated data (labels, held-out
// templates), and training on the real SGL templates (held-out templates, every slot >= 99%).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdlib>
#include <set>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/random.h"
#include "gnnav/models/goal_model.h"
#include "gnnav/runtime/goal_parser.h"
#include "gnnav/train/goal_trainer.h"
#include "test_data.h"

namespace gnnav::train {
namespace {

TEST(GoalModel, TokenizesIntoLowerCaseWords) {
  EXPECT_EQ(models::tokenize("I'd like a cooked Egg!"),
            (std::vector<std::string>{"i", "d", "like", "a", "cooked", "egg"}));
  EXPECT_EQ(models::tokenize("  "), std::vector<std::string>{});
  EXPECT_EQ(models::tokenize("Put the ButterKnife, 2x."),
            (std::vector<std::string>{"put", "the", "butterknife", "2x"}));
}

TEST(GoalModel, BatchJoinsEveryWordToItsSentence) {
  const auto b =
      models::GoalBatch::from_sentences({models::Matrix<float>::Ones(3, 2), models::Matrix<float>::Ones(1, 2)}, 2);
  ASSERT_EQ(b.x.rows(), 6);  // 4 words and 2 sentence rows
  EXPECT_EQ(b.sentence_rows, (std::vector<int32_t>{4, 5}));
  EXPECT_EQ(b.prev, (std::vector<int32_t>{4, 0, 1, 5, 4, 5}));
  EXPECT_EQ(b.next, (std::vector<int32_t>{1, 2, 4, 5, 4, 5}));
  EXPECT_EQ(b.sentence_of, (std::vector<int32_t>{4, 4, 4, 5, 4, 5}));
  // Each sentence's pointer candidates: its words, then its own row ("no word names it").
  EXPECT_EQ(b.pointer_rows, (std::vector<int32_t>{0, 1, 2, 4, 3, 5}));
  EXPECT_EQ(b.pointer_begin, (std::vector<int32_t>{0, 4, 6}));
  EXPECT_EQ(b.x.row(4).squaredNorm(), 0.0f);
  ASSERT_EQ(b.graph.num_edges(), 4);
  EXPECT_EQ(b.graph.dst_begin[5] - b.graph.dst_begin[4], 3);  // sentence 0 hears its 3 words
  EXPECT_EQ(b.graph.dst_begin[6] - b.graph.dst_begin[5], 1);
}

models::GoalVocabulary tiny_vocabulary() {
  models::GoalVocabulary v;
  v.types = {{"bread", "bread"},          {"butterknife", "butter knife"},
             {"cellphone", "cell phone"}, {"knife", "knife"},
             {"potato", "potato"},        {"tomato", "tomato"},
             {"toaster", "toaster"}};
  v.lexicon = {{"phone", "cellphone"}, {"toast", "bread"}};
  v.defaults = {{"cook", "bread", "toaster"}, {"cut", "*", "knife"}, {"clean", "*", "sink"}};
  v.index();
  return v;
}

models::GoalModelFile tiny_model() {
  models::GoalModelConfig c;
  c.token_dim = 3;
  c.hidden = 2;
  c.slot_features = 2;
  c.key_dim = 2;
  models::GoalModelFile m(c);
  for (size_t i = 0; i < m.params.values.size(); ++i) m.params.values[i] = 0.01f * static_cast<float>(i % 7);
  m.tokens = {"bread", "cut", "knife"};
  m.token_vectors = models::Matrix<float>::Identity(3, 3);
  m.vocabulary = tiny_vocabulary();
  return m;
}

TEST(GoalModel, FileRoundTripsAndRefusesCorruption) {
  const std::string bytes = models::serialize_goal_model(tiny_model());
  // The fuzzer's seed is this model, byte for byte (GNNAV_WRITE_FIXTURES=1 rewrites it).
  const auto fixture = ::gnnav::testing::fixtures() / "models" / "tiny_goal.safetensors";
  if (std::getenv("GNNAV_WRITE_FIXTURES")) write_file_atomically(fixture, bytes);
  EXPECT_EQ(read_whole_file(fixture), bytes);
  const auto back = models::parse_goal_model(bytes, "tiny");
  EXPECT_EQ(back.tokens, tiny_model().tokens);
  EXPECT_EQ(back.params.values, tiny_model().params.values);
  EXPECT_EQ(back.vocabulary.types, tiny_vocabulary().types);
  EXPECT_EQ(back.vocabulary.lexicon, tiny_vocabulary().lexicon);
  ASSERT_EQ(back.vocabulary.defaults.size(), 3u);
  EXPECT_EQ(back.vocabulary.defaults[0].subject, "toaster");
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
  EXPECT_THROW(runtime::GoalParser::from_bytes(
                   read_whole_file(::gnnav::testing::fixtures() / "models" / "tiny.safetensors"), "tiny"),
               Error);
  runtime::GoalParser p = runtime::GoalParser::from_bytes(bytes, "tiny");
  const auto g = p.parse("Cut the bread!");
  EXPECT_EQ(g.sgl(), g.action + " " + g.object + " " + g.subject);
  for (double c : g.confidence) EXPECT_TRUE(c > 0 && c <= 1) << c;
}

// An ensemble is one file: version 3 with its member count, each member's tensors read back;
// a file that declares more members than it holds, or a version this gnnav does not read, is
// refused with the reason. Members that are all the same model predict what that model does.
TEST(GoalModel, EnsembleFileRoundTripsAndAveragesItsMembers) {
  models::GoalModelFile m = tiny_model();
  models::GoalParameters other = m.params;
  for (float& v : other.values) v = -v;
  m.ensemble = {other, m.params};
  const std::string bytes = models::serialize_goal_model(m);
  // A fuzzer's seed too (GNNAV_WRITE_FIXTURES=1 rewrites it).
  const auto fixture = ::gnnav::testing::fixtures() / "models" / "tiny_goal_ensemble.safetensors";
  if (std::getenv("GNNAV_WRITE_FIXTURES")) write_file_atomically(fixture, bytes);
  EXPECT_EQ(read_whole_file(fixture), bytes);
  const auto back = models::parse_goal_model(bytes, "trio");
  ASSERT_EQ(back.ensemble.size(), 2u);
  EXPECT_EQ(back.params.values, m.params.values);
  EXPECT_EQ(back.ensemble[0].values, other.values);
  EXPECT_EQ(back.ensemble[1].values, m.params.values);
  EXPECT_EQ(back.metadata.count("gnnav_goal_members"), 0u) << "the reader's own key is not an extra";
  EXPECT_EQ(models::serialize_goal_model(back), bytes);
  auto refused = [](const std::string& b) {
    try {
      models::parse_goal_model(b, "trio");
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  auto with = [&](const std::string& from, const std::string& to) {
    std::string b = bytes;
    const size_t at = b.find(from);
    return at == std::string::npos ? std::string() : b.replace(at, from.size(), to);
  };
  // The header's JSON has the same length after each edit, so the offsets stay valid.
  EXPECT_NE(refused(with("\"gnnav_goal_members\":\"3\"", "\"gnnav_goal_members\":\"4\""))
                .find("fewer tensors than its 4 members"),
            std::string::npos);
  EXPECT_NE(refused(with("\"gnnav_goal_members\":\"3\"", "\"gnnav_goal_members\":\"x\"")).find("gnnav_goal_members"),
            std::string::npos);
  EXPECT_NE(refused(with("\"gnnav_format_version\":\"3\"", "\"gnnav_format_version\":\"4\"")).find("versions 2 and 3"),
            std::string::npos);
  EXPECT_NE(refused(with("\"gnnav_format_version\":\"3\"", "\"gnnav_format_version\":\"2\"")).find("extra tensors"),
            std::string::npos)
      << "a version-2 file holds one model";

  models::GoalModelFile same = tiny_model();
  same.ensemble = {same.params, same.params};
  const models::Matrix<float> x = models::Matrix<float>::Identity(3, 3);
  const auto one = models::GoalPredictor(tiny_model()).predict(x);
  const auto three = models::GoalPredictor(same).predict(x);
  EXPECT_EQ(three.task, one.task);
  EXPECT_EQ(three.object_word, one.object_word);
  EXPECT_EQ(three.subject_word, one.subject_word);
  for (size_t k = 0; k < models::kGoalSlots; ++k) EXPECT_NEAR(three.probability[k], one.probability[k], 1e-12) << k;
  // A second member certain of the first's task (its bias 50 higher): the average is halfway
  // between the first's probability and 1; the pointers, which the bias does not touch, stay.
  models::GoalModelFile sure = tiny_model();
  sure.ensemble = {sure.params};
  sure.ensemble[0].tensor("task.bias")(0, one.task) += 50;
  const auto two = models::GoalPredictor(sure).predict(x);
  EXPECT_EQ(two.task, one.task);
  EXPECT_NEAR(two.probability[0], (one.probability[0] + 1) / 2, 1e-12);
  EXPECT_NEAR(two.probability[1], one.probability[1], 1e-12);
}

// A pointed word becomes a type: the longest label around it, its singular, the lexicon, or one
// typing error away; and each task fills the subject by its rule.
TEST(GoalVocabulary, NamesTypesAndDecodesEveryTask) {
  const auto v = tiny_vocabulary();
  auto at = [&](const std::string& text, size_t i) { return v.type_at(models::tokenize(text), i); };
  EXPECT_EQ(at("cut it with the butter knife", 5), "butterknife");
  EXPECT_EQ(at("cut it with the butter knife", 4), "butterknife");
  EXPECT_EQ(at("the bread knife", 2), "knife");
  EXPECT_EQ(at("two potatoes", 1), "potato");
  EXPECT_EQ(at("tomatoes", 0), "tomato");
  EXPECT_EQ(at("my phone", 1), "cellphone");
  EXPECT_EQ(at("a tomatoe", 1), "tomato");
  EXPECT_EQ(at("the colander", 1), "");
  EXPECT_EQ(models::one_edit_neighbour("knfie", {"knife", "knight"}), "knife");
  EXPECT_EQ(models::one_edit_neighbour("cat", {"cut"}), "") << "a three-letter word is corrected by a swap only";
  EXPECT_EQ(models::one_edit_neighbour("mgu", {"mud", "mug"}), "mug");
  EXPECT_EQ(models::one_edit_neighbour("bake", {"bike", "cake"}), "") << "ambiguous";
  const auto tokens = models::tokenize("make me some toast");
  auto named = [&](size_t i) { return v.type_at(tokens, i); };
  using G = std::array<std::string, 3>;
  EXPECT_EQ(models::decode_goal(v, 1, 3, -1, tokens.size(), named), (G{"cook", "bread", "toaster"}))
      << "the household default";
  EXPECT_EQ(models::decode_goal(v, 2, 3, -1, tokens.size(), named), (G{"cut", "bread", "knife"}));
  EXPECT_EQ(models::decode_goal(v, 0, 3, 3, tokens.size(), named), (G{"clean", "bread", "sink"}))
      << "clean is always at the sink";
  EXPECT_EQ(models::decode_goal(v, 4, 3, 1, tokens.size(), named), (G{"contain", "bread", "hand"}));
  EXPECT_EQ(models::decode_goal(v, 3, 3, -1, tokens.size(), named), (G{"contain", "bread", "unknown"}));
  EXPECT_EQ(models::decode_goal(v, 4, -1, -1, tokens.size(), named), (G{"contain", "unknown", "hand"}));
  EXPECT_EQ(models::decode_goal(v, 1, 0, -1, tokens.size(), named), (G{"cook", "unknown", "unknown"}))
      << "\"make\" names no type";
  // A pointed subject that cannot do the task is where the object is, not the subject.
  auto w = v;
  w.subjects["cut"] = {"knife", "butterknife"};
  const auto in_bowl = models::tokenize("slice the tomato in the toaster");
  auto named2 = [&](size_t i) { return w.type_at(in_bowl, i); };
  EXPECT_EQ(models::decode_goal(w, 2, 2, 5, in_bowl.size(), named2), (G{"cut", "tomato", "knife"}));
  auto x = v;
  x.types["pan"] = "pan", x.types["stoveburner"] = "stove burner";
  const auto pan = models::tokenize("put the egg in the pan and turn the stove burner on");
  auto named3 = [&](size_t i) { return x.type_at(pan, i); };
  EXPECT_EQ(models::decode_goal(x, 1, 2, 10, pan.size(), named3)[2], "pan") << "the vessel, not the burner under it";
  EXPECT_EQ(models::decode_goal(v, 2, 2, 5, in_bowl.size(), named2), (G{"cut", "tomato", "toaster"}))
      << "no subject list: any type";
}

// Random vectors, but the nouns near one another (the colander near the cup and mug): a
// stand-in for GloVe's "things" region.
models::WordVectors toy_vectors(std::vector<std::string> words, const std::vector<std::string>& nouns, int dim) {
  std::sort(words.begin(), words.end());
  words.erase(std::unique(words.begin(), words.end()), words.end());
  Rng rng(5);
  std::vector<float> rows;
  for (const auto& w : words) {
    const bool noun = std::find(nouns.begin(), nouns.end(), w) != nouns.end();
    for (int d = 0; d < dim; ++d)
      rows.push_back(static_cast<float>((noun && d == 0 ? 2.0 : 0.0) + rng.uniform_double() - 0.5));
  }
  return models::WordVectors::from_rows(dim, std::move(words), std::move(rows));
}

// Trained on a small generated set, the pointer puts a noun it never saw in the object slot: the
// decoded object is the runtime's nearest type, but the pointed word is the unseen noun.
// Clean and delivery requests over six nouns, and toy vectors that also know "colander".
struct PointerData {
  GoalDataset d;
  models::WordVectors vectors;
};
PointerData pointer_data() {
  GoalDataset d;
  d.vocabulary = tiny_vocabulary();
  d.vocabulary.types["cup"] = "cup", d.vocabulary.types["mug"] = "mug", d.vocabulary.types["sink"] = "sink";
  d.vocabulary.index();
  const std::vector<std::string> nouns = {"cup", "mug", "bread", "potato", "tomato", "knife"};
  const std::vector<std::string> frames = {
      "wash the dirty X", "please rinse my X",  "the X needs cleaning", "could you scrub that X",
      "bring me the X",   "hand me a X please", "i want the X"};
  for (const auto& n : nouns)
    for (size_t f = 0; f < frames.size(); ++f) {
      std::string text = frames[f];
      text.replace(text.find('X'), 1, n);
      GoalExample e;
      e.text = text;
      e.task = f < 4 ? 0 : 4;
      const auto toks = models::tokenize(text);
      e.object_words = {static_cast<int>(std::find(toks.begin(), toks.end(), n) - toks.begin())};
      e.goal = {"x", n, "x"};
      d.train.push_back(e);
    }
  std::vector<std::string> words = {"colander", "sink", "hand", "cell", "phone", "butter", "toaster"};
  for (const auto& e : d.train)
    for (const auto& t : models::tokenize(e.text)) words.push_back(t);
  std::vector<std::string> all_nouns = nouns;
  all_nouns.push_back("colander");
  return {d, toy_vectors(words, all_nouns, 8)};
}

TEST(GoalParser, PointsAtANounNeverSeenInTraining) {
  const auto [d, vectors] = pointer_data();
  GoalTrainOptions o;
  o.steps = 300;
  o.batch = 16;
  o.progress = false;
  const auto r = train_goal_parser(d, vectors, o);
  EXPECT_GT(r.train.slot[1], 0.95);
  runtime::GoalParser parser =
      runtime::GoalParser::from_bytes(models::serialize_goal_model(r.model), "trained", &vectors);
  const auto g = parser.parse("wash the dirty colander");
  EXPECT_EQ(g.task, "clean");
  EXPECT_EQ(g.subject, "sink");
  EXPECT_EQ(g.object_word, 3) << "the pointer did not choose \"colander\"";
  EXPECT_NE(g.object, "unknown") << "the unseen noun maps onto a type (the nearest in the vectors)";
  EXPECT_GT(g.confidence[1], 0.5);
}

// A few quiet steps in small batches: the trainer's arithmetic, not a useful parser.
GoalTrainOptions brief_training(int steps) {
  GoalTrainOptions o;
  o.batch = 16;
  o.progress = false;
  o.steps = steps;
  return o;
}

TEST(GoalTrainer, KeepsTheMovingAverageOfTheWeightsWhenAsked) {
  const auto [d, vectors] = pointer_data();
  GoalTrainOptions o = brief_training(1);
  const std::vector<float> one = train_goal_parser(d, vectors, o).model.params.values;
  o.steps = 2;
  const std::vector<float> two = train_goal_parser(d, vectors, o).model.params.values;
  o.ema_decay = 0.25;
  const std::vector<float> avg = train_goal_parser(d, vectors, o).model.params.values;
  ASSERT_EQ(avg.size(), two.size());
  EXPECT_NE(avg, two);
  for (size_t i = 0; i < avg.size(); ++i) ASSERT_NEAR(avg[i], 0.25f * one[i] + 0.75f * two[i], 1e-6f) << i;
}

// An ensemble's members are the single models of its seeds, bit for bit.
TEST(GoalTrainer, TrainsAnEnsembleFromConsecutiveSeeds) {
  const auto [d, vectors] = pointer_data();
  GoalTrainOptions o = brief_training(20);
  o.seed = 4;
  const auto first = train_goal_parser(d, vectors, o);
  o.seed = 5;
  const auto second = train_goal_parser(d, vectors, o);
  o.seed = 4;
  o.members = 2;
  const auto both = train_goal_parser(d, vectors, o);
  ASSERT_EQ(both.model.ensemble.size(), 1u);
  EXPECT_EQ(both.model.params.values, first.model.params.values);
  EXPECT_EQ(both.model.ensemble[0].values, second.model.params.values);
  EXPECT_NEAR(both.final_loss, (first.final_loss + second.final_loss) / 2, 1e-12);
  o.members = 0;
  EXPECT_THROW(train_goal_parser(d, vectors, o), Error);
}

TEST(GoalData, LabelsFollowTheTemplatesAndHoldOutWholeTemplates) {
  GNNAV_REQUIRE_SHARED("instructions/sgl_templates.json");
  GoalSources src;
  src.sgl_templates = ::gnnav::testing::shared_data() / "instructions" / "sgl_templates.json";
  src.object_types = ::gnnav::testing::shared_data() / "thor" / "object_types.csv";
  GoalDataOptions o;
  o.phrasings_per_task = 200;
  const auto d = make_goal_dataset(src, o);
  EXPECT_GT(d.templates, 700);
  EXPECT_NEAR(d.held_out_templates, d.templates / 5, 30);
  EXPECT_EQ(d.phrasings, 1000);
  // Held-out templates are whole templates: their sentences are (almost) never training
  // sentences too (two templates of a group may differ only where a filling makes them equal).
  std::set<std::string> train_texts;
  for (const auto& e : d.train) train_texts.insert(e.text);
  int overlap = 0;
  for (const auto& e : d.test) overlap += train_texts.count(e.text) > 0;
  EXPECT_LT(overlap, static_cast<int>(d.test.size()) / 20) << "held-out sentences also in training";
  bool cut = false, cook_default = false, delivery = false, clean = false;
  std::vector<GoalExample> all = d.train;
  all.insert(all.end(), d.test.begin(), d.test.end());
  for (const auto& e : all) {
    const auto tokens = models::tokenize(e.text);
    if (e.group.rfind("phrasing/", 0) != 0) {  // (phrasings may carry a typing error in the named word)
      for (int w : e.object_words) ASSERT_EQ(d.vocabulary.type_at(tokens, static_cast<size_t>(w)), e.goal[1]) << e.text;
    }
    if (e.text == "Cut the bread with the knife.") cut = e.goal == std::array<std::string, 3>{"cut", "bread", "knife"};
    if (e.text == "Cook the egg.")
      cook_default = cook_default || e.goal == std::array<std::string, 3>{"cook", "egg", "pan"};
    if (e.goal[0] == "contain" && e.goal[2] == "hand") delivery = true;
    if (e.goal[0] == "clean") clean = clean || e.goal[2] == "sink";
  }
  EXPECT_TRUE(cut) << "the cut templates, filled and labelled";
  EXPECT_TRUE(cook_default) << "\"Cook the egg.\" names no appliance: the household default";
  EXPECT_TRUE(delivery);
  EXPECT_TRUE(clean);
}

}  // namespace
}  // namespace gnnav::train
