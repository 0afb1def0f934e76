#pragma once
// Whether a thing's name says what it holds. English names many holders after what they hold: a
// towel holder, a toilet paper hanger, a tv stand, a spice rack, a bread box, a bookshelf. Visual
// Genome rarely photographs them (its "towel holder" has 24 relationships, "hand towel holder"
// none), so their counts cannot say what they hold; their names can, with nothing learnt from
// the scenes the robot will search. A name holds `target` by name when
//   1. it is a compound, words "M H" or one word "MH" that WordNet knows as a holding thing
//      (bookshelf = book + shelf; not glassbottle, glass + bottle, which holds no glass), and
//   2. its head H is a holding thing: its physical WordNet sense is a kind of container
//      (box, bin, basket, tray), holding device (holder), supporting structure (rack) or support
//      (stand, shelf, hanger), and
//   3. its modifier M is the target: the same words or the same WordNet sense ("tv" and
//      "television"), Match::kExact; or the target's head noun (a "towel holder" for a hand
//      towel), Match::kHead, the weaker evidence. Not the other way: a hand towel holder is
//      not named for every towel.
// A "tv remote" is not a holder of televisions (a remote is a device, not a holding one), and a
// "night stand" holds no nights unless a night is the target. Not told apart: a modifier that
// says what the holder is made of ("glass bottle" for a glass). Both names go through the names
// stage (NameNormalizer) first.
#include <cstddef>
#include <string>
#include <string_view>
#include <unordered_set>
#include <vector>

#include "gnnav/names/vocabulary_match.h"

namespace gnnav::names {

class NamedHolder {
 public:
  enum class Match { kNone, kHead, kExact };
  struct Pair {
    size_t holder = 0, target = 0;  // indices into the names given to pairs()
    Match match = Match::kNone;
    bool operator==(const Pair&) const = default;
  };
  explicit NamedHolder(const NameNormalizer& normalizer);
  // Whether `holder`'s name says it holds `target` (raw names: "TowelHolder", "Towel").
  bool holds(std::string_view holder, std::string_view target) const { return match(holder, target) != Match::kNone; }
  Match match(std::string_view holder, std::string_view target) const;
  // Every (holder, target) pair of `names` (indices) where the first holds the second by name,
  // by holder then target: each name is normalised and looked up once, so a vocabulary of
  // thousands takes milliseconds.
  std::vector<Pair> pairs(const std::vector<std::string>& names) const;
  // Whether a word or phrase names a holding thing (rule 2): "holder", "shelf", "box".
  bool is_holding_thing(const std::string& head) const;

 private:
  struct Name {
    std::string canonical, last;  // "hand towel", "towel"
    uint32_t sense = 0;           // its physical WordNet sense (0: none)
  };
  Name parse(std::string_view raw) const;
  // The modifier of a holder's name when its head is a holding thing ("towel" of "towel holder");
  // for a one-word name, the whole word (matched against targets' heads by prefix).
  bool holder_modifier(const Name& holder, Name& modifier, bool& one_word) const;
  Match match(const Name& holder, const Name& modifier, bool one_word, const Name& target) const;

  const NameNormalizer& normalizer_;
  VocabularyMatcher senses_;              // physical senses only: an empty vocabulary
  std::unordered_set<uint32_t> holding_;  // container, holding device, supporting structure, support (physical)
};

}  // namespace gnnav::names
