#include "gnnav/names/vocabulary_match.h"

#include <algorithm>
#include <charconv>
#include <utility>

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

// Every kind `synset` is (itself included), each with its fewest hypernym steps from it, in
// breadth-first order (so by steps).
std::vector<std::pair<uint32_t, int>> kinds_of(uint32_t synset) {
  const WordNet& wn = WordNet::instance();
  std::vector<std::pair<uint32_t, int>> out = {{synset, 0}};
  std::unordered_set<uint32_t> seen = {synset};
  for (size_t i = 0; i < out.size() && out[i].second < 20; ++i)
    for (uint32_t h : wn.synset(out[i].first).hypernyms)
      if (seen.insert(h).second) out.emplace_back(h, out[i].second + 1);
  return out;
}

// Fewest hypernym steps from `synset` up to a synset with none (WordNet's root, entity).
int root_depth(uint32_t synset, std::unordered_map<uint32_t, int>& memo) {
  if (const auto it = memo.find(synset); it != memo.end()) return it->second;
  const auto up = WordNet::instance().synset(synset).hypernyms;
  int depth = 0;
  if (!up.empty()) {
    depth = 1 << 20;
    for (uint32_t h : up) depth = std::min(depth, 1 + root_depth(h, memo));
  }
  memo.emplace(synset, depth);
  return depth;
}

}  // namespace

const char* match_name(VocabularyMatch::How how) {
  switch (how) {
    case VocabularyMatch::How::kExact: return "exact";
    case VocabularyMatch::How::kSynonym: return "synonym";
    case VocabularyMatch::How::kSurface: return "surface";
    case VocabularyMatch::How::kKindOf: return "kind of";
    case VocabularyMatch::How::kHead: return "head";
    case VocabularyMatch::How::kRelative: return "relative";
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
  index_kinds(vocabulary);
}

void VocabularyMatcher::index_kinds(const std::vector<std::string>& vocabulary) {
  vocabulary_ = vocabulary;
  for (size_t i = 0; i < vocabulary.size(); ++i) {
    const uint32_t sense = sense_of_[vocabulary[i]];
    if (sense == 0) continue;
    for (const auto& [kind, steps] : kinds_of(sense)) {
      below_[kind].push_back(Below{steps, i});
      root_depth(kind, depth_);
    }
  }
}

std::vector<VocabularyMatch> VocabularyMatcher::relatives(std::string_view raw) const {
  const std::string name = normalizer_.canonical(raw);
  const uint32_t sense = name.empty() ? 0 : physical_sense(name);
  if (sense == 0) return {};
  std::vector<VocabularyMatch> best(vocabulary_.size());  // per vocabulary name
  std::vector<int> best_up(vocabulary_.size(), 0);
  for (const auto& [kind, up] : kinds_of(sense)) {
    if (up > options_.max_relative_steps) break;
    const auto it = below_.find(kind);
    if (it == below_.end() || depth_.at(kind) < options_.min_common_depth) continue;
    for (const Below& b : it->second) {
      const int steps = up + b.steps;
      VocabularyMatch& m = best[b.name];
      const bool better =
          m.how == VocabularyMatch::How::kNone || steps < m.steps || (steps == m.steps && up < best_up[b.name]);
      if (steps > options_.max_relative_steps || !better) continue;
      const NounSynset common = WordNet::instance().synset(kind);
      m = {vocabulary_[b.name], VocabularyMatch::How::kRelative, steps,
           common.lemmas.empty() ? "" : common.lemmas.front()};
      best_up[b.name] = up;
    }
  }
  std::vector<VocabularyMatch> out;
  for (VocabularyMatch& m : best)
    if (m.how != VocabularyMatch::How::kNone) out.push_back(std::move(m));
  return out;
}

VocabularyMatch VocabularyMatcher::relative(std::string_view raw) const {
  // relatives() keeps the vocabulary's order, so the first of the fewest steps wins ties; among
  // equal steps the more specific common kind (fewer steps up) was already kept per name.
  VocabularyMatch best;
  for (VocabularyMatch& m : relatives(raw))
    if (best.how == VocabularyMatch::How::kNone || m.steps < best.steps) best = std::move(m);
  return best;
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
  return WordNet::instance().reaches(synset, ancestors);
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
  if (const std::string* v = find_sense(sense)) return {*v, VocabularyMatch::How::kSynonym, 0, {}};
  for (uint32_t whole : surface_wholes(sense))
    if (const std::string* v = find_sense(whole)) return {*v, VocabularyMatch::How::kSurface, 1, {}};
  std::vector<uint32_t> frontier = wn.synset(sense).hypernyms;
  for (int step = 1; step <= options_.max_hypernym_steps && !frontier.empty(); ++step) {
    std::vector<uint32_t> next;
    for (uint32_t h : frontier) {
      if (const std::string* v = find_sense(h)) return {*v, VocabularyMatch::How::kKindOf, step, {}};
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
  if (const std::string* v = find(name)) return {*v, VocabularyMatch::How::kExact, 0, {}};
  if (VocabularyMatch m = by_synset(name); m.how != VocabularyMatch::How::kNone) return m;
  const size_t space = name.rfind(' ');
  if (space == std::string::npos) return {};
  const std::string head = name.substr(space + 1);
  if (const std::string* v = find(head)) return {*v, VocabularyMatch::How::kHead, 0, {}};
  if (const uint32_t sense = physical_sense(head); sense != 0)
    if (const std::string* v = find_sense(sense)) return {*v, VocabularyMatch::How::kHead, 0, {}};
  return {};
}

}  // namespace gnnav::names
