#pragma once
// A fixed set of 64-bit keys for membership tests in a hot loop: open addressing with linear
// probing in a power-of-two table at most half full, so a test reads about one cache line.
// The trainer asks it whether each drawn negative pair is a training edge, 255,000 times an
// epoch on a 300k-edge graph; std::unordered_set walked a bucket chain (a division and two
// dependent loads) per test, 5% of the epoch.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace gnnav {

class KeySet {
 public:
  KeySet() = default;
  explicit KeySet(const std::vector<uint64_t>& keys) {
    size_t capacity = 16;
    while (capacity < 2 * keys.size()) capacity *= 2;
    slots_.assign(capacity, kEmpty);
    mask_ = capacity - 1;
    for (uint64_t k : keys) insert(k);
  }
  bool contains(uint64_t key) const {
    if (key == kEmpty) return has_empty_key_;
    if (slots_.empty()) return false;
    for (size_t i = slot_of(key);; i = (i + 1) & mask_) {
      if (slots_[i] == key) return true;
      if (slots_[i] == kEmpty) return false;
    }
  }
  // Asks the cache for the line where contains(key) starts looking, to test a key drawn a
  // few steps ahead without waiting on memory (the table is 4 MB at 255,000 keys).
  void prefetch(uint64_t key) const {
    if (!slots_.empty()) __builtin_prefetch(slots_.data() + slot_of(key));
  }

 private:
  static constexpr uint64_t kEmpty = ~uint64_t{0};  // marks a free slot; the key itself is a flag
  // Fibonacci hashing: the multiply's high bits, well mixed for keys like (u << 32) | v.
  size_t slot_of(uint64_t key) const { return static_cast<size_t>((key * 0x9E3779B97F4A7C15ull) >> 32) & mask_; }
  void insert(uint64_t key) {
    if (key == kEmpty) {
      has_empty_key_ = true;
      return;
    }
    size_t i = slot_of(key);
    while (slots_[i] != kEmpty && slots_[i] != key) i = (i + 1) & mask_;
    slots_[i] = key;
  }
  std::vector<uint64_t> slots_;
  size_t mask_ = 0;
  bool has_empty_key_ = false;
};

}  // namespace gnnav
