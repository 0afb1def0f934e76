#include "gnnav/names/vocabulary_match.h"

#include <charconv>

namespace gnnav::names {
namespace {

// "table.n.02" -> table's second noun sense; 0 when WordNet has no such sense.
uint32_t named_sense(const std::string& name) {
  const size_t n = name.rfind(".n.");
  if (n == std::string::npos) return 0;
  int sense = 0;
  const char* first = name.data() + n + 3;
  if (std::from_chars(first, name.data() + name.size(), sense).ec != std::errc() || sense < 1) return 0;
  const auto senses = WordNet::instance().noun_synsets(name.substr(0, n));
  return static_cast<size_t>(sense) <= senses.size() ? senses[static_cast<size_t>(sense) - 1] : 0;
}

}  // namespace

const char* match_name(VocabularyMatch::How how) {
  switch (how) {
    case VocabularyMatch::How::kExact: return "exact";
    case VocabularyMatch::How::kSynonym: return "synonym";
    case VocabularyMatch::How::kSurface: return "surface";
    case VocabularyMatch::How::kKindOf: return "kind of";
    case VocabularyMatch::How::kHead: return "head";
    case VocabularyMatch::How::kNone: return "none";
  }
  return "none";
}

VocabularyMatcher::VocabularyMatcher(const std::vector<std::string>& vocabulary, const NameNormalizer& normalizer,
                                     Options options)
    : normalizer_(normalizer), options_(options) {
  const WordNet& wn = WordNet::instance();
  for (uint32_t s : wn.noun_synsets("surface")) surfaces_.insert(s);
  if (const auto object = wn.noun_synsets("object"); !object.empty()) objects_.insert(object.front());  // object.n.01
  if (const auto organism = wn.noun_synsets("organism"); !organism.empty())
    organisms_.insert(organism.front());  // organism.n.01
  for (const std::string& v : vocabulary) {
    const std::string name = normalizer_.canonical(v);
    names_.emplace(name, v);  // the first spelling wins
    uint32_t sense = 0;
    if (options_.senses)
      if (const auto it = options_.senses->find(v); it != options_.senses->end()) sense = named_sense(it->second);
    if (sense == 0) sense = physical_sense(name);
    if (sense != 0) by_sense_.emplace(sense, v);
    sense_of_.emplace(v, sense);
  }
  // A surface also stands for its whole when no name does (the rule of step 3 read backwards: a
  // vocabulary that says "tabletop" where another says "table"), so a kind of table finds it.
  for (const std::string& v : vocabulary)  // in order: the first surface of a whole wins
    for (uint32_t whole : surface_wholes(sense_of_[v])) by_sense_.emplace(whole, v);
}

const std::string* VocabularyMatcher::find(const std::string& normalized) const {
  const auto it = names_.find(normalized);
  return it == names_.end() ? nullptr : &it->second;
}

const std::string* VocabularyMatcher::find_sense(uint32_t synset) const {
  const auto it = by_sense_.find(synset);
  return it == by_sense_.end() ? nullptr : &it->second;
}

// Whether some chain of hypernyms leads from the synset to one of `ancestors`.
bool VocabularyMatcher::is_a(uint32_t synset, const std::unordered_set<uint32_t>& ancestors) const {
  const WordNet& wn = WordNet::instance();
  std::vector<uint32_t> frontier = {synset};
  for (int depth = 0; depth < 20 && !frontier.empty(); ++depth) {
    std::vector<uint32_t> next;
    for (uint32_t s : frontier) {
      if (ancestors.count(s)) return true;
      const auto up = wn.synset(s).hypernyms;
      next.insert(next.end(), up.begin(), up.end());
    }
    frontier.swap(next);
  }
  return false;
}

uint32_t VocabularyMatcher::physical_sense(const std::string& lemma) const {
  const std::vector<uint32_t> senses = WordNet::instance().noun_synsets(lemma);
  for (uint32_t s : senses)
    if (is_a(s, objects_) && !is_a(s, organisms_)) return s;
  return senses.empty() ? 0 : senses.front();
}

VocabularyMatch VocabularyMatcher::by_synset(const std::string& lemma) const {
  const WordNet& wn = WordNet::instance();
  const uint32_t sense = physical_sense(lemma);
  if (sense == 0) return {};
  if (const std::string* v = find_sense(sense)) return {*v, VocabularyMatch::How::kSynonym, 0};
  for (uint32_t whole : surface_wholes(sense))
    if (const std::string* v = find_sense(whole)) return {*v, VocabularyMatch::How::kSurface, 1};
  std::vector<uint32_t> frontier = wn.synset(sense).hypernyms;
  for (int step = 1; step <= options_.max_hypernym_steps && !frontier.empty(); ++step) {
    std::vector<uint32_t> next;
    for (uint32_t h : frontier) {
      if (const std::string* v = find_sense(h)) return {*v, VocabularyMatch::How::kKindOf, step};
      const auto up = wn.synset(h).hypernyms;
      next.insert(next.end(), up.begin(), up.end());
    }
    frontier.swap(next);
  }
  return {};
}

std::vector<uint32_t> VocabularyMatcher::surface_wholes(uint32_t sense) const {
  if (sense == 0 || !is_a(sense, surfaces_)) return {};
  return WordNet::instance().synset(sense).part_of;
}

uint32_t VocabularyMatcher::sense_of(std::string_view raw) const {
  if (const auto it = sense_of_.find(std::string(raw)); it != sense_of_.end()) return it->second;
  const std::string name = normalizer_.canonical(raw);
  return name.empty() ? 0 : physical_sense(name);
}

VocabularyMatch VocabularyMatcher::match(std::string_view raw) const {
  const std::string name = normalizer_.canonical(raw);
  if (name.empty()) return {};
  if (const std::string* v = find(name)) return {*v, VocabularyMatch::How::kExact, 0};
  if (VocabularyMatch m = by_synset(name); m.how != VocabularyMatch::How::kNone) return m;
  const size_t space = name.rfind(' ');
  if (space == std::string::npos) return {};
  const std::string head = name.substr(space + 1);
  if (const std::string* v = find(head)) return {*v, VocabularyMatch::How::kHead, 0};
  if (const uint32_t sense = physical_sense(head); sense != 0)
    if (const std::string* v = find_sense(sense)) return {*v, VocabularyMatch::How::kHead, 0};
  return {};
}

}  // namespace gnnav::names
