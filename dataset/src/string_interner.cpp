#include "gnnav/dataset/string_interner.h"

#include <algorithm>
#include <cstring>

namespace gnnav::dataset {

namespace {

// The n ≤ 8 bytes at p as a little-endian word, zero-padded: two overlapping loads instead of a
// call to memcpy with a variable size (the bytes where they overlap are the same bytes).
uint64_t load_partial(const char* p, size_t n) {
  if (n >= 8) {
    uint64_t w;
    std::memcpy(&w, p, 8);
    return w;
  }
  if (n >= 4) {
    uint32_t lo, hi;
    std::memcpy(&lo, p, 4);
    std::memcpy(&hi, p + n - 4, 4);
    return lo | (static_cast<uint64_t>(hi) << (8 * (n - 4)));
  }
  if (n == 0) return 0;
  const auto byte = [p](size_t i) { return static_cast<uint64_t>(static_cast<unsigned char>(p[i])); };
  return byte(0) | (byte(n / 2) << (8 * (n / 2))) | (byte(n - 1) << (8 * (n - 1)));
}

// A 64-bit finaliser (MurmurHash3's): every input bit reaches the low bits the table indexes by.
uint64_t mix(uint64_t h) {
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  h *= 0xc4ceb9fe1a85ec53ull;
  h ^= h >> 33;
  return h;
}

}  // namespace

StringInterner::StringInterner() : offsets_{0}, slots_(1024) {}

StringInterner::Key StringInterner::key_of(std::string_view s) {
  Key k;
  k.size = static_cast<uint32_t>(s.size());
  for (size_t i = 0; i < 3; ++i) {
    const size_t at = 8 * i;
    k.words[i] = s.size() > at ? load_partial(s.data() + at, std::min<size_t>(8, s.size() - at)) : 0;
  }
  // A short string's words are the string: their mix is its hash. A longer one's hash also
  // takes its other bytes, 8 at a time.
  uint64_t h = k.words[0] ^ (k.words[1] * 0x9e3779b97f4a7c15ull) ^ (k.words[2] * 0xc2b2ae3d27d4eb4full) ^ s.size();
  for (size_t i = kInlineBytes; i < s.size(); i += 8)
    h = (h ^ load_partial(s.data() + i, std::min<size_t>(8, s.size() - i))) * 0x100000001b3ull;
  k.hash = mix(h);
  return k;
}

bool StringInterner::matches(const Slot& slot, const Key& k, std::string_view s) const {
  return slot.size == k.size && slot.words[0] == k.words[0] && slot.words[1] == k.words[1] &&
         slot.words[2] == k.words[2] && (k.size <= kInlineBytes || str(slot.id) == s);
}

uint32_t StringInterner::find(std::string_view s) const {
  const Key k = key_of(s);
  const size_t mask = slots_.size() - 1;
  for (size_t i = k.hash & mask;; i = (i + 1) & mask) {
    const Slot& slot = slots_[i];
    if (slot.id == kNotFound) return kNotFound;
    if (matches(slot, k, s)) return slot.id;
  }
}

uint32_t StringInterner::intern(std::string_view s, uint64_t occurrences) {
  return intern_key(s, key_of(s), occurrences);
}

void StringInterner::intern_batch(const std::string_view* s, size_t n, uint32_t* ids) {
  batch_keys_.resize(n);
  const size_t mask = slots_.size() - 1;
  for (size_t i = 0; i < n; ++i) {
    batch_keys_[i] = key_of(s[i]);
    __builtin_prefetch(&slots_[batch_keys_[i].hash & mask]);
  }
  for (size_t i = 0; i < n; ++i) ids[i] = intern_key(s[i], batch_keys_[i], 1);
}

uint32_t StringInterner::intern_key(std::string_view s, const Key& k, uint64_t occurrences) {
  const size_t mask = slots_.size() - 1;
  for (size_t i = k.hash & mask;; i = (i + 1) & mask) {
    Slot& slot = slots_[i];
    if (slot.id == kNotFound) {
      const uint32_t id = size();
      arena_.append(s);
      offsets_.push_back(arena_.size());
      counts_.push_back(occurrences);
      slot = Slot{{k.words[0], k.words[1], k.words[2]}, k.size, id};
      if (static_cast<size_t>(size()) * 2 > slots_.size()) grow();
      return id;
    }
    if (matches(slot, k, s)) {
      counts_[slot.id] += occurrences;
      return slot.id;
    }
  }
}

void StringInterner::grow() { rehash(slots_.size() * 2); }

void StringInterner::reserve(size_t n) {
  size_t want = slots_.size();
  while (n * 2 > want) want *= 2;
  if (want > slots_.size()) rehash(want);
  offsets_.reserve(n + 1);
  counts_.reserve(n);
}

void StringInterner::rehash(size_t slot_count) {
  std::vector<Slot> slots(slot_count);
  const size_t mask = slots.size() - 1;
  for (const Slot& old : slots_) {
    if (old.id == kNotFound) continue;
    size_t i = key_of(str(old.id)).hash & mask;
    while (slots[i].id != kNotFound) i = (i + 1) & mask;
    slots[i] = old;
  }
  slots_.swap(slots);
}

}  // namespace gnnav::dataset
