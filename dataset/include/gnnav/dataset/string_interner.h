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
  // n calls of intern(). Faster for a batch (a reader's image, ~100 strings): every short
  // string's cache line is asked of memory before the first is compared, so the batch waits
  // about one memory latency instead of one per string.
  void intern_batch(const std::string_view* s, size_t n, uint32_t* ids);
  // The id of `s` or kNotFound, without adding.
  static constexpr uint32_t kNotFound = 0xffffffffu;
  uint32_t find(std::string_view s) const;

  std::string_view str(uint32_t id) const {
    return std::string_view(arena_).substr(offsets_[id], offsets_[id + 1] - offsets_[id]);
  }
  uint64_t count(uint32_t id) const { return counts_[id]; }
  uint32_t size() const { return static_cast<uint32_t>(counts_.size()); }

 private:
  // A direct-mapped cache of short strings in front of the table. Visual Genome's names follow
  // Zipf's law, so a few thousand lines serve most occurrences, and a hit costs one 32-byte line
  // (the string inline, zero-padded) instead of a probe, a slot, an offset and the arena bytes:
  // four cache misses in a table of 90k names. Only hits skip the table; ids are the same.
  struct CacheLine {
    uint64_t words[3];
    uint32_t size = 0xffffffffu;  // no string has this size: the line is empty
    uint32_t id = kNotFound;
  };
  static constexpr size_t kCacheBits = 12, kInlineBytes = sizeof(CacheLine::words);
  // A short string as its cache line holds it, and the line it maps to.
  struct LineKey {
    uint64_t words[3];
    uint32_t size;
    uint32_t line;
  };
  static LineKey line_key(std::string_view s);
  // The id of the short string `s` with key `k`, through its cache line.
  uint32_t intern_short(std::string_view s, const LineKey& k, uint64_t occurrences);
  struct Slot {
    uint32_t id = kNotFound;  // kNotFound: empty
    uint32_t hash = 0;        // low 32 bits of the hash, to skip most string compares
  };
  static uint64_t hash(std::string_view s);
  uint32_t intern_in_table(std::string_view s, uint64_t occurrences);
  void grow();
  std::string arena_;              // all strings back to back
  std::vector<uint64_t> offsets_;  // size()+1 entries into arena_
  std::vector<uint64_t> counts_;
  std::vector<Slot> slots_;  // open addressing, linear probing
  std::vector<CacheLine> cache_;
  std::vector<LineKey> batch_keys_;  // intern_batch's scratch
};

}  // namespace gnnav::dataset
