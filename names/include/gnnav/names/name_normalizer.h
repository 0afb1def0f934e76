#pragma once
// Turns the free-text names of Visual Genome (and AI2-THOR types, and detector labels) into
// canonical categories, so that "Knives", "knife ", "KNIFE." and "butter knives" land where they
// belong. The steps, in order:
//   1. text clean-up (clean_text): NFKC, Unicode lower-casing, camelCase split for names that
//      start upper-case and have no spaces ("CounterTop" -> "counter top", "TVStand" -> "tv
//      stand"), punctuation to spaces (periods are dropped, "t.v." -> "tv"; hyphens and
//      apostrophes inside words are kept), whitespace collapsed and trimmed;
//   2. aliases (Xu et al. format, "canonical,alias,alias,..."), looked up on the cleaned text;
//   3. plural to singular with WordNet's morphology (last word of a phrase, or the whole
//      collocation when WordNet knows it), keeping pluralia tantum ("glasses", "pants", ...);
//   4. compound joining: "counter top" -> "countertop" when WordNet has the joined noun and not
//      the two-word one;
//   5. aliases once more, for forms that only match after steps 3-4.
// The same steps serve the dataset stage and the runtime's label mapping, so both agree; that
// is why they live in a library of their own (gnnav_names: ICU for Unicode, WordNet's files).
#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>
#include <unordered_map>
#include <unordered_set>
#include <vector>

namespace gnnav::names {

// Step 1 alone. Returns "" for a name with no letters or digits.
std::string clean_text(std::string_view raw, bool split_camel_case = true);

// alias -> canonical, both stored cleaned. Later lines do not override earlier ones, so a
// user's mapping file loaded first takes precedence over the general lists loaded after it.
class AliasTable {
 public:
  // Lines "canonical,alias,alias,..." (Xu et al.) or "alias<TAB>canonical"; '#' starts a
  // comment line. Throws gnnav::Error with the line number on a malformed line.
  void load(const std::filesystem::path& path, bool split_camel_case = true);
  void load_text(std::string_view text, const std::string& name, bool split_camel_case = true);
  void add(std::string_view canonical, std::string_view alias, bool split_camel_case = true);
  // The canonical form of an already-cleaned name, or nullptr.
  const std::string* lookup(const std::string& cleaned) const;
  size_t size() const { return map_.size(); }

 private:
  std::unordered_map<std::string, std::string> map_;
};

// WordNet's noun morphology over WordNet's own dictionary files (Debian's wordnet-base):
// "morphy", the exception list noun.exc and the detachment rules (-s, -ses, -xes, -zes, -ches,
// -shes, -men, -ies), checked against the noun index. Why not libwordnet's morphstr: it
// reads and binary-searches the index file on disk for every candidate, about half a
// millisecond per name, which made the full Visual Genome take 23 s instead of 2. Here the
// index (sorted, as WordNet ships it) is mapped into memory and binary-searched there: a
// fraction of a microsecond a lookup over an array of line starts (found with memchr in about
// 2 ms), so a command that normalises a hundred names starts at once: parsing the whole index
// into a hash table took 40 ms. tests/dataset check
// this against libwordnet's morphstr word for word. Read-only, so safe to share between
// threads. Created on first use; throws gnnav::Error when the dictionary cannot be found
// (WNSEARCHDIR, else /usr/share/wordnet).
// Noun synsets and their relations (data.noun), for the names stage's map between vocabularies
// (names/vocabulary_match.h): which synsets a lemma has, most frequent sense first, and which
// synsets each points to as its hypernyms ("countertop" is a kind of "tabletop") or as the whole
// it is a part of ("countertop" is part of a "counter").
struct NounSynset {
  uint32_t offset = 0;              // the synset's byte offset in data.noun: its id
  std::vector<std::string> lemmas;  // "electric_refrigerator", "fridge"
  std::vector<uint32_t> hypernyms;  // @ and @i
  std::vector<uint32_t> part_of;    // #p: the wholes it is a part of
  std::string gloss;
};

class WordNet {
 public:
  static const WordNet& instance();
  // The noun synsets of a lemma (spaces or underscores), most frequent sense first; empty when
  // WordNet has no such noun.
  std::vector<uint32_t> noun_synsets(const std::string& lemma) const;
  // The synset at `offset`; throws gnnav::Error naming data.noun and the offset when there is
  // no synset line there.
  NounSynset synset(uint32_t offset) const;
  bool is_noun(const std::string& lemma_with_underscores) const { return tagged_count(lemma_with_underscores) >= 0; }
  // morphy for one noun: the first base form WordNet gives, or "" (none, or already a base).
  std::string base_form(const std::string& word) const;
  // The singular of a noun phrase, or the phrase unchanged (see step 3 above).
  std::string singular(const std::string& phrase) const;
  // "counter top" -> "countertop" when only the joined noun is in WordNet (step 4).
  std::string join_compound(const std::string& phrase) const;
  // Whether some chain of hypernyms leads from `synset` (itself included) to one of `kinds`
  // (20 steps at most: WordNet's deepest noun is 19 below entity).
  bool reaches(uint32_t synset, const std::unordered_set<uint32_t>& kinds) const;

 private:
  WordNet();
  int tagged_count(const std::string& lemma) const;  // -1 when not a noun lemma
  struct SortedLines {
    std::string_view text;         // the mapped file (index.noun from its first lemma line)
    std::vector<uint32_t> starts;  // where each line starts: the binary search's probes
    // Each line's first word's first 8 bytes, big-endian and zero-padded: compared as numbers
    // they order as the words do, so most probes decide without reading the mapped text (two
    // cache misses a probe became one; a name's lookups were most of its canonical form).
    std::vector<uint64_t> prefixes;
    void index(std::string_view file_text);                    // sets text, starts and prefixes
    std::string_view find(std::string_view first_word) const;  // that line, or empty
  };
  SortedLines index_, exceptions_;
  std::string_view data_;  // data.noun, mapped (its pages are read only when a synset is)
  std::string data_path_;
};

struct NameNormalizerOptions {
  bool split_camel_case = true;  // step 1's camelCase split
  bool singularize = true;       // step 3
  bool join_compounds = true;    // step 4
};

class NameNormalizer {
 public:
  NameNormalizer(const AliasTable* aliases, NameNormalizerOptions options);
  // The canonical category of a raw name ("" when nothing is left).
  std::string canonical(std::string_view raw) const;
  const NameNormalizerOptions& options() const { return options_; }

 private:
  const AliasTable* aliases_;
  NameNormalizerOptions options_;
};

}  // namespace gnnav::names
