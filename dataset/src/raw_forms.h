#pragma once
// The raw strings a vocabulary has met (names or predicates as the sources spell them), each with
// the id its canonical form got and its occurrences: the cache through which each distinct string
// is normalised once, and the record of what the reports list under each category or predicate.
//
// Why not a map per category: a hash map from string to id and one from string to count under
// each category cost two heap nodes per distinct string (80,000 at full scale), a tenth of a
// full-scale build in malloc, hashing and freeing. Here the strings are interned once, the ids
// and counts are vectors by raw id, and the lists are grouped by id once, before the reports.
#include <cstdint>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "gnnav/dataset/string_interner.h"

namespace gnnav::dataset {

struct RawCount {
  std::string_view raw;
  uint64_t count;
};

class RawForms {
 public:
  // The id of `raw`: the cached one, or new_id() for a string not met before. Its occurrences
  // are added either way.
  template <class NewId>
  uint32_t id_of(std::string_view raw, uint64_t occurrences, NewId&& new_id) {
    const uint32_t before = strings_.size();
    const uint32_t r = strings_.intern(raw, occurrences);
    if (r < before) return ids_[r];
    ids_.push_back(kUnset);  // stays so if new_id() throws: the sizes still agree
    return ids_[r] = new_id();
  }
  // Room for n strings in all.
  void reserve(size_t n) {
    strings_.reserve(n);
    ids_.reserve(n);
  }
  bool contains(std::string_view raw) const { return strings_.find(raw) != StringInterner::kNotFound; }
  uint32_t size() const { return strings_.size(); }

  // Groups the raw strings by id, for the ids below `ids` (the markers above are not listed).
  // After the last id_of().
  void index(uint32_t ids);
  // Appends the raw strings whose id is `id`, with their occurrences (after index()).
  void append_listed(uint32_t id, std::vector<RawCount>& out) const;

 private:
  static constexpr uint32_t kUnset = 0xfffffff0u;  // above any id: never listed
  StringInterner strings_;
  std::vector<uint32_t> ids_;    // by raw id
  std::vector<uint32_t> begin_;  // index(): the raw ids of id i are order_[begin_[i], begin_[i+1])
  std::vector<uint32_t> order_;
};

// Under which category each raw name is reported, when categories merge (same-thing merges) or
// when a synset is the category (then one raw name is reported under several). `names` holds
// the names' own categories.
class RawNameReport {
 public:
  // Synset mode: `raw` counted once more under category `id`.
  void add(uint32_t id, std::string_view raw, uint64_t occurrences);
  // The raw names of `from` are reported under `to` from now on.
  void merge(uint32_t from, uint32_t to, uint32_t categories);
  // After the last add() and merge(): groups the synset mode's pairs by category.
  void index();
  // The raw names reported under `id`, one entry per string (equal strings summed), most
  // frequent first, ties by name.
  void list(const RawForms& names, uint32_t id, std::vector<RawCount>& out) const;

 private:
  // The categories whose own raw names are listed under `id`.
  void origins(uint32_t id, std::vector<uint32_t>& out) const;

  StringInterner synset_raws_;                    // synset mode's raw names
  std::unordered_map<uint64_t, uint64_t> pairs_;  // (category << 32 | raw) -> occurrences
  std::vector<std::pair<uint64_t, uint64_t>> sorted_pairs_;
  std::vector<std::vector<uint32_t>> merged_in_;  // per category, the others reported under it
  std::vector<char> moved_out_;                   // per category: its own raw names went elsewhere
};

// The list sorted as the reports print it: most frequent first, ties by name.
void sort_for_report(std::vector<RawCount>& v);

}  // namespace gnnav::dataset
