#pragma once
// A name onto the name another vocabulary uses for the same thing, through WordNet: AI2-THOR's
// "CounterTop" onto Visual Genome's "counter", "Desk" onto "table", "Fridge" onto
// "refrigerator". Both sides go through the names stage (NameNormalizer) first. Relations are
// followed between synsets, not words, so a word's other senses never match: each name stands
// for one sense, the one the vocabulary gives (VG's object_synsets.json: "table" is table.n.02,
// the furniture) or else its most frequent sense that is a physical object and not a living
// thing (so "table" is the furniture, not a table of data, "blinds" window blinds, not blind
// people, and "poster" the sign, not the person who posts it), or its first. Then the first
// step that reaches a vocabulary name's sense wins:
//   1. exact:    the normalised name is in the vocabulary;
//   2. synonym:  its sense is a vocabulary name's sense (fridge and electric_refrigerator);
//   3. surface:  when that sense is a kind of surface, the whole it is the surface of: what sits
//                on a countertop sits on the counter (WordNet: countertop is part of a counter
//                and a kind of work surface). Only surfaces: a drawer is part of a desk, but
//                what is in the drawer is not on the desk;
//   4. kind of:  its hypernyms, nearest first, up to Options::max_hypernym_steps (a desk is a
//                kind of table);
//   5. head:     for a phrase WordNet does not know, its head noun, the last word ("side
//                table" -> table), by steps 1-2 only.
// Otherwise unmatched. Every result says which step produced it, so reports can show the map.
// relative() goes one step further, for an open vocabulary (a robot asked for a stapler when the
// model knows pens and laptops): the vocabulary name whose sense is WordNet's nearest relative of
// the name's, through the most specific kind both are (stapler and laptop are both machines).
// A vocabulary name whose sense is a surface also stands for the whole it is the surface of,
// when no other name does (a vocabulary that says "tabletop" for the table), so "desk", a kind
// of table, reaches it.
#include <cstdint>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

#include "gnnav/names/name_normalizer.h"

namespace gnnav::names {

struct VocabularyMatch {
  enum class How { kExact, kSynonym, kSurface, kKindOf, kHead, kRelative, kNone };
  std::string name;  // the vocabulary's name ("" when unmatched)
  How how = How::kNone;
  int steps = 0;    // WordNet relations followed
  std::string via;  // kRelative: the kind both are (its first lemma, "machine")
};

const char* match_name(VocabularyMatch::How how);

class VocabularyMatcher {
 public:
  struct Options {
    int max_hypernym_steps = 2;  // step 4: "desk -> table" is one; beyond two, kinds get vague
    // The vocabulary's own senses, name -> "table.n.02" (WordNet's lemma.pos.sense names, as in
    // VG's object_synsets.json); names without one take their first physical-object sense.
    const std::unordered_map<std::string, std::string>* senses = nullptr;
    // relative(): the path's length, up from the name to the common kind and down to the
    // vocabulary's name, and how specific the common kind must be (hypernym steps below WordNet's
    // root, entity): "artifact" (4) says little, "container" (6) and "device" (6) say where a
    // thing is kept; "food" is 4, so 4 is the least that still lets cheese reach food.
    int max_relative_steps = 6;
    int min_common_depth = 4;
  };
  // `vocabulary` holds the other side's names, normalised here by `normalizer`.
  VocabularyMatcher(const std::vector<std::string>& vocabulary, const NameNormalizer& normalizer, Options options);
  VocabularyMatcher(const std::vector<std::string>& vocabulary, const NameNormalizer& normalizer)
      : VocabularyMatcher(vocabulary, normalizer, Options{}) {}
  // The vocabulary name for `raw` (raw as the other side spells it: "CounterTop").
  VocabularyMatch match(std::string_view raw) const;
  // The vocabulary name nearest to `raw` in WordNet's tree of kinds (How::kRelative): among the
  // vocabulary names whose sense shares a kind with raw's at least Options::min_common_depth
  // deep, the one at the fewest steps up and down (at most Options::max_relative_steps), then the
  // vocabulary's order. Unmatched (kNone) when WordNet does
  // not know the name or no name is near enough. Does not try match()'s steps first.
  VocabularyMatch relative(std::string_view raw) const;
  // Every vocabulary name relative() considers, each once at its fewest steps (through its most
  // specific common kind), in the vocabulary's order: for a caller that weighs the candidates by
  // more than WordNet (runtime::LabelMapper: by the word vectors too).
  std::vector<VocabularyMatch> relatives(std::string_view raw) const;
  // The WordNet sense a name stands for, by the rule above (a vocabulary name's own sense when
  // Options::senses gives one); 0 when WordNet has none.
  uint32_t sense_of(std::string_view raw) const;
  // When `sense` is a kind of surface, the wholes it is the surface of (countertop -> counter);
  // otherwise none.
  std::vector<uint32_t> surface_wholes(uint32_t sense) const;

 private:
  VocabularyMatch by_synset(const std::string& lemma) const;  // steps 2-4
  const std::string* find(const std::string& normalized) const;
  const std::string* find_sense(uint32_t synset) const;
  // The lemma's first noun sense that is a physical object and not an organism, else its
  // first; 0 when WordNet has none.
  uint32_t physical_sense(const std::string& lemma) const;
  bool is_a(uint32_t synset, const std::unordered_set<uint32_t>& ancestors) const;
  void index_kinds(const std::vector<std::string>& vocabulary);  // below_ and depth_, for relative()

  const NameNormalizer& normalizer_;
  Options options_;
  std::unordered_map<std::string, std::string> names_;           // normalised -> the vocabulary's spelling
  std::unordered_map<uint32_t, std::string> by_sense_;           // a name's sense -> its spelling
  std::unordered_map<std::string, uint32_t> sense_of_;           // a vocabulary spelling -> its sense
  std::unordered_set<uint32_t> surfaces_, objects_, organisms_;  // "surface"; object.n.01; organism.n.01
  struct Below {
    int steps = 0;    // from the kind down to the vocabulary name's sense
    size_t name = 0;  // the name's index in the vocabulary
  };
  std::vector<std::string> vocabulary_;
  std::unordered_map<uint32_t, std::vector<Below>> below_;  // each kind a vocabulary sense is: its names
  std::unordered_map<uint32_t, int> depth_;                 // those kinds' steps below the root
};

}  // namespace gnnav::names
