// Holders named for what they hold, on the real WordNet of Debian's wordnet-base.
#include "gnnav/names/named_holder.h"

#include <gtest/gtest.h>

#include <utility>
#include <vector>

namespace gnnav::names {
namespace {

const NameNormalizer& normalizer() {
  static const NameNormalizer n(nullptr, NameNormalizerOptions{});
  return n;
}

TEST(NamedHolder, AHolderNamedForTheTargetHoldsIt) {
  const NamedHolder named(normalizer());
  EXPECT_TRUE(named.holds("TowelHolder", "Towel"));
  EXPECT_TRUE(named.holds("HandTowelHolder", "HandTowel"));
  EXPECT_TRUE(named.holds("towel rack", "bath towel"));  // a holder of a kind holds its particular kinds
  EXPECT_TRUE(named.holds("ToiletPaperHanger", "ToiletPaper"));
  EXPECT_TRUE(named.holds("spice rack", "spice"));
  EXPECT_TRUE(named.holds("bread box", "bread"));
  EXPECT_TRUE(named.holds("shoe rack", "shoes"));  // plurals go through the names stage
  EXPECT_TRUE(named.holds("bookshelf", "book"));   // one word: book + shelf
  // Everyday holders, written from a home, not from any benchmark's list.
  for (const auto& [holder, target] :
       std::vector<std::pair<const char*, const char*>>{{"toothbrush holder", "toothbrush"},
                                                        {"paper towel holder", "paper towel"},
                                                        {"coat rack", "coat"},
                                                        {"wine rack", "wine"},
                                                        {"magazine rack", "magazine"},
                                                        {"umbrella stand", "umbrella"},
                                                        {"soap dish", "soap"},
                                                        {"flower vase", "flowers"},
                                                        {"fruit bowl", "fruit"},
                                                        {"pen holder", "pen"}})
    EXPECT_TRUE(named.holds(holder, target)) << holder << " for " << target;
}

TEST(NamedHolder, TheModifierMayNameTheTargetBySenseOrByItsHeadNoun) {
  const NamedHolder named(normalizer());
  EXPECT_TRUE(named.holds("TVStand", "Television"));  // tv and television: one WordNet sense
  EXPECT_EQ(named.match("TVStand", "Television"), NamedHolder::Match::kExact);
  EXPECT_EQ(named.match("HandTowelHolder", "Towel"), NamedHolder::Match::kNone);  // not every towel is a hand towel
  EXPECT_EQ(named.match("TowelHolder", "HandTowel"), NamedHolder::Match::kHead);
  EXPECT_EQ(named.match("TowelHolder", "Towel"), NamedHolder::Match::kExact);
}

TEST(NamedHolder, NamesThatDoNotSayWhatTheyHoldHoldNothingByName) {
  const NamedHolder named(normalizer());
  EXPECT_FALSE(named.holds("TowelHolder", "Toilet"));    // another target
  EXPECT_FALSE(named.holds("tv remote", "Television"));  // a remote is not a holding thing
  EXPECT_FALSE(named.holds("CoffeeTable", "Coffee"));    // nor is a table, in WordNet's kinds
  EXPECT_FALSE(named.holds("DeskLamp", "Desk"));         // the other way round
  EXPECT_FALSE(named.holds("NightStand", "Book"));
  EXPECT_FALSE(named.holds("Towel", "Towel"));                 // a thing does not hold itself
  EXPECT_FALSE(named.holds("PaperTowelRoll", "ToiletPaper"));  // "paper towel" ends in towel, not paper
  EXPECT_FALSE(named.holds("", "Towel"));
  EXPECT_FALSE(named.holds("glassbottle", "Glass"));  // a one-word compound WordNet does not know
}

TEST(NamedHolder, HoldingThingsAreContainersHoldingDevicesAndSupports) {
  const NamedHolder named(normalizer());
  for (const char* head : {"holder", "hanger", "rack", "stand", "shelf", "box", "bin", "basket", "tray"})
    EXPECT_TRUE(named.is_holding_thing(head)) << head;
  for (const char* head : {"remote", "lamp", "table", "paper", "towel", "roll", "no such word"})
    EXPECT_FALSE(named.is_holding_thing(head)) << head;
}

TEST(NamedHolder, PairsOfAVocabularyAreThoseHoldsFinds) {
  const NamedHolder named(normalizer());
  const std::vector<std::string> names = {"towel",      "towel holder", "toilet",   "hand towel holder",
                                          "hand towel", "television",   "tv stand", "bookshelf",
                                          "book",       "night stand"};
  std::vector<NamedHolder::Pair> expected;
  for (size_t h = 0; h < names.size(); ++h)
    for (size_t t = 0; t < names.size(); ++t)
      if (const auto m = named.match(names[h], names[t]); m != NamedHolder::Match::kNone) expected.push_back({h, t, m});
  EXPECT_EQ(named.pairs(names), expected);
  using M = NamedHolder::Match;
  const std::vector<NamedHolder::Pair> by_hand = {
      {1, 0, M::kExact}, {1, 4, M::kHead}, {3, 4, M::kExact}, {6, 5, M::kExact}, {7, 8, M::kExact}};
  EXPECT_EQ(expected, by_hand);
}

}  // namespace
}  // namespace gnnav::names
