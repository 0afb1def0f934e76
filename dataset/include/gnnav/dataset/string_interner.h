#pragma once
// Interns byte strings to dense ids (0, 1, 2, ... in first-seen order) and counts how often each
// was seen. The dataset reader meets each of Visual Genome's ~90k distinct names tens of times;
// interning keeps only one copy and turns every later occurrence into one hash probe, which is
// what makes per-distinct-name normalisation (ICU, WordNet) affordable.
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

namespace gnnav::dataset {

class StringInterner {
 public:
  StringInterner();
  // The id of `s`, adding it if new; increments its occurrence count.
  uint32_t intern(std::string_view s, uint64_t occurrences = 1);
  // Interns s[0, n) in order, once each, writing their ids to ids[0, n): the ids and counts of
  // n calls of intern(). Faster for a batch (a reader's image, ~100 strings): every string's
  // slot is asked of memory before the first is compared, so the batch waits about one memory
  // latency instead of one per string.
  void intern_batch(const std::string_view* s, size_t n, uint32_t* ids);
  // The id of `s` or kNotFound, without adding.
  static constexpr uint32_t kNotFound = 0xffffffffu;
  uint32_t find(std::string_view s) const;

  std::string_view str(uint32_t id) const {
    return std::string_view(arena_).substr(offsets_[id], offsets_[id + 1] - offsets_[id]);
  }
  uint64_t count(uint32_t id) const { return counts_[id]; }
  uint32_t size() const { return static_cast<uint32_t>(counts_.size()); }
  // Room for n strings in all, so that interning up to n grows nothing.
  void reserve(size_t n);

 private:
  // An open-addressing table (linear probing, at most half full) whose slots hold a string's
  // first 24 bytes inline, zero-padded, with its size and id. Visual Genome's names are
  // nearly all shorter, so a lookup reads one slot and, for a short string, nothing else: the
  // table's slot, an offset and the arena bytes were three dependent cache misses in a table of
  // 90k names. Longer strings also compare their arena bytes.
  struct Slot {
    uint64_t words[3];
    uint32_t size;
    uint32_t id = kNotFound;  // kNotFound: empty
  };
  static constexpr size_t kInlineBytes = sizeof(Slot::words);
  // A string's slot contents and its hash.
  struct Key {
    uint64_t words[3];
    uint32_t size;
    uint64_t hash;
  };
  static Key key_of(std::string_view s);
  bool matches(const Slot& slot, const Key& k, std::string_view s) const;
  uint32_t intern_key(std::string_view s, const Key& k, uint64_t occurrences);
  void grow();
  void rehash(size_t slot_count);  // a power of two above twice size()
  std::string arena_;              // all strings back to back
  std::vector<uint64_t> offsets_;  // size()+1 entries into arena_
  std::vector<uint64_t> counts_;
  std::vector<Slot> slots_;
  std::vector<Key> batch_keys_;  // intern_batch's scratch
};

}  // namespace gnnav::dataset
