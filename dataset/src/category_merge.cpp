#include "gnnav/dataset/category_merge.h"

#include <simdjson.h>

#include <numeric>

#include "gnnav/common/error.h"
#include "gnnav/names/vocabulary_match.h"

namespace gnnav::dataset {
namespace {

// Union-find whose root is always the smallest index, so the earliest spelling names a set.
struct EarliestRoot {
  std::vector<uint32_t> parent;
  explicit EarliestRoot(size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0u); }
  uint32_t find(uint32_t x) {
    while (parent[x] != x) x = parent[x] = parent[parent[x]];
    return x;
  }
  void join(uint32_t a, uint32_t b) {
    a = find(a), b = find(b);
    if (a != b) parent[std::max(a, b)] = std::min(a, b);
  }
};

}  // namespace

std::unordered_map<std::string, std::string> read_object_synsets(const std::string& path) {
  simdjson::dom::parser parser;
  simdjson::dom::object names;
  if (const auto e = parser.load(path).get(names); e != simdjson::SUCCESS)
    throw Error(path + ": expected VG's object_synsets.json, an object of name -> synset (" +
                simdjson::error_message(e) + ")");
  std::unordered_map<std::string, std::string> out;
  for (const auto field : names) {
    std::string_view sense;
    if (field.value.get(sense) != simdjson::SUCCESS)
      throw Error(path + ": the value of \"" + std::string(field.key) +
                  "\" is not a string (expected a synset such as \"table.n.02\")");
    out.emplace(std::string(field.key), std::string(sense));
  }
  return out;
}

std::vector<uint32_t> same_thing_merges(const std::vector<std::string>& names, const names::NameNormalizer& normalizer,
                                        const std::unordered_map<std::string, std::string>* senses) {
  names::VocabularyMatcher::Options options;
  options.senses = senses;
  const names::VocabularyMatcher matcher(names, normalizer, options);
  std::vector<uint32_t> sense(names.size());
  std::unordered_map<uint32_t, uint32_t> first_with_sense;
  EarliestRoot sets(names.size());
  for (uint32_t i = 0; i < names.size(); ++i) {
    sense[i] = matcher.sense_of(names[i]);
    if (sense[i] == 0) continue;
    const auto [it, fresh] = first_with_sense.emplace(sense[i], i);
    if (!fresh) sets.join(it->second, i);
  }
  for (uint32_t i = 0; i < names.size(); ++i)
    for (uint32_t whole : matcher.surface_wholes(sense[i]))
      if (const auto it = first_with_sense.find(whole); it != first_with_sense.end()) sets.join(it->second, i);
  std::vector<uint32_t> into(names.size());
  for (uint32_t i = 0; i < names.size(); ++i) into[i] = sets.find(i);
  return into;
}

}  // namespace gnnav::dataset
