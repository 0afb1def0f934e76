// The names stage's map between vocabularies, on the real WordNet of Debian's wordnet-base:
// AI2-THOR types onto Visual Genome names.
#include "gnnav/names/vocabulary_match.h"

#include <gtest/gtest.h>

#include "gnnav/common/error.h"

namespace gnnav::names {
namespace {

TEST(WordNetSynsets, CountertopIsAKindOfTabletopAndPartOfACounter) {
  const WordNet& wn = WordNet::instance();
  const auto senses = wn.noun_synsets("countertop");
  ASSERT_EQ(senses.size(), 1u);
  const NounSynset s = wn.synset(senses[0]);
  EXPECT_EQ(s.lemmas, std::vector<std::string>{"countertop"});
  ASSERT_EQ(s.hypernyms.size(), 1u);
  EXPECT_EQ(wn.synset(s.hypernyms[0]).lemmas.front(), "tabletop");
  ASSERT_EQ(s.part_of.size(), 1u);
  EXPECT_EQ(wn.synset(s.part_of[0]).lemmas.front(), "counter");
  EXPECT_NE(s.gloss.find("counter"), std::string::npos);
  // Senses come most frequent first, and spaces work as underscores.
  EXPECT_EQ(wn.noun_synsets("dining table"), wn.noun_synsets("dining_table"));
  EXPECT_GT(wn.noun_synsets("table").size(), 3u);
  EXPECT_TRUE(wn.noun_synsets("no such noun here").empty());
}

TEST(WordNetSynsets, AnOffsetThatStartsNoSynsetIsAnErrorNamingTheFileAndByte) {
  const WordNet& wn = WordNet::instance();
  const uint32_t good = wn.noun_synsets("countertop").at(0);
  try {
    wn.synset(good + 3);
    FAIL() << "no error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("data.noun: byte " + std::to_string(good + 3)), std::string::npos) << e.what();
  }
  EXPECT_THROW(wn.synset(0), Error);  // the licence header
  EXPECT_THROW(wn.synset(0xffffffffu), Error);
}

TEST(VocabularyMatch, ThorTypesReachTheVisualGenomeNamesOfTheSameThings) {
  const NameNormalizer normalizer(nullptr, {});
  const std::vector<std::string> vg = {"counter",      "table", "sink",  "shelf", "cabinet",
                                       "refrigerator", "bed",   "towel", "chair"};
  const VocabularyMatcher m(vg, normalizer);
  struct Case {
    const char* thor;
    const char* vg;
    VocabularyMatch::How how;
  };
  for (const Case& c :
       std::vector<Case>{{"Sink", "sink", VocabularyMatch::How::kExact},
                         {"CounterTop", "counter", VocabularyMatch::How::kSurface},
                         {"Desk", "table", VocabularyMatch::How::kKindOf},
                         {"DiningTable", "table", VocabularyMatch::How::kHead},  // WordNet: a table laid for a meal
                         {"Fridge", "refrigerator", VocabularyMatch::How::kKindOf},
                         {"SideTable", "table", VocabularyMatch::How::kHead},
                         {"Shelves", "shelf", VocabularyMatch::How::kExact}}) {
    const VocabularyMatch got = m.match(c.thor);
    EXPECT_EQ(got.name, c.vg) << c.thor;
    EXPECT_EQ(got.how, c.how) << c.thor << ": " << match_name(got.how);
  }
  // A drawer is part of a desk or a chest, but not their surface: what is in it is not on them.
  EXPECT_EQ(m.match("Drawer").how, VocabularyMatch::How::kNone);
  // "holder" alone is another sense: heads map by name and synonym only.
  EXPECT_EQ(m.match("TowelHolder").name, "");
  EXPECT_EQ(m.match("").how, VocabularyMatch::How::kNone);
}

}  // namespace
}  // namespace gnnav::names
