#include "gnnav/dataset/string_interner.h"

#include <cstring>

namespace gnnav::dataset {

StringInterner::StringInterner() : offsets_{0}, slots_(1024), cache_(size_t{1} << kCacheBits) {}

uint64_t StringInterner::hash(std::string_view s) {
  // FNV-1a over 8-byte words then the tail, finished with a 64-bit mix: names are short, so
  // this is a handful of multiplies, and the mix spreads low bits for the power-of-two table.
  uint64_t h = 0xcbf29ce484222325ull ^ s.size();
  size_t i = 0;
  for (; i + 8 <= s.size(); i += 8) {
    uint64_t w;
    std::memcpy(&w, s.data() + i, 8);
    h = (h ^ w) * 0x100000001b3ull;
  }
  for (; i < s.size(); ++i) h = (h ^ static_cast<unsigned char>(s[i])) * 0x100000001b3ull;
  h ^= h >> 33;
  h *= 0xff51afd7ed558ccdull;
  h ^= h >> 33;
  return h;
}

uint32_t StringInterner::find(std::string_view s) const {
  uint64_t h = hash(s);
  size_t mask = slots_.size() - 1;
  for (size_t i = h & mask;; i = (i + 1) & mask) {
    const Slot& slot = slots_[i];
    if (slot.id == kNotFound) return kNotFound;
    if (slot.hash == static_cast<uint32_t>(h) && str(slot.id) == s) return slot.id;
  }
}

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

}  // namespace

StringInterner::LineKey StringInterner::line_key(std::string_view s) {
  LineKey k;
  k.size = static_cast<uint32_t>(s.size());
  for (size_t i = 0; i < 3; ++i) {
    const size_t at = 8 * i;
    k.words[i] = s.size() > at ? load_partial(s.data() + at, s.size() - at) : 0;
  }
  // The words are already the string; one multiply-shift of their mix picks the line.
  const uint64_t mix =
      (k.words[0] ^ (k.words[1] * 0x9e3779b97f4a7c15ull) ^ (k.words[2] * 0xc2b2ae3d27d4eb4full) ^ s.size()) *
      0xff51afd7ed558ccdull;
  k.line = static_cast<uint32_t>(mix >> (64 - kCacheBits));
  return k;
}

uint32_t StringInterner::intern_short(std::string_view s, const LineKey& k, uint64_t occurrences) {
  CacheLine& line = cache_[k.line];
  if (line.size == k.size && line.words[0] == k.words[0] && line.words[1] == k.words[1] &&
      line.words[2] == k.words[2]) {
    counts_[line.id] += occurrences;
    return line.id;
  }
  const uint32_t id = intern_in_table(s, occurrences);
  line = CacheLine{{k.words[0], k.words[1], k.words[2]}, k.size, id};
  return id;
}

uint32_t StringInterner::intern(std::string_view s, uint64_t occurrences) {
  if (s.size() > kInlineBytes) return intern_in_table(s, occurrences);
  return intern_short(s, line_key(s), occurrences);
}

void StringInterner::intern_batch(const std::string_view* s, size_t n, uint32_t* ids) {
  batch_keys_.resize(n);
  for (size_t i = 0; i < n; ++i) {
    if (s[i].size() > kInlineBytes) continue;
    batch_keys_[i] = line_key(s[i]);
    __builtin_prefetch(&cache_[batch_keys_[i].line]);
  }
  for (size_t i = 0; i < n; ++i)
    ids[i] = s[i].size() > kInlineBytes ? intern_in_table(s[i], 1) : intern_short(s[i], batch_keys_[i], 1);
}

uint32_t StringInterner::intern_in_table(std::string_view s, uint64_t occurrences) {
  uint64_t h = hash(s);
  size_t mask = slots_.size() - 1;
  for (size_t i = h & mask;; i = (i + 1) & mask) {
    Slot& slot = slots_[i];
    if (slot.id == kNotFound) {
      const uint32_t id = size();
      arena_.append(s);
      offsets_.push_back(arena_.size());
      counts_.push_back(occurrences);
      slot = Slot{id, static_cast<uint32_t>(h)};
      if (static_cast<size_t>(size()) * 2 > slots_.size()) grow();
      return id;
    }
    if (slot.hash == static_cast<uint32_t>(h) && str(slot.id) == s) {
      counts_[slot.id] += occurrences;
      return slot.id;
    }
  }
}

void StringInterner::grow() {
  std::vector<Slot> slots(slots_.size() * 2);
  size_t mask = slots.size() - 1;
  for (uint32_t id = 0; id < size(); ++id) {
    uint64_t h = hash(str(id));
    size_t i = h & mask;
    while (slots[i].id != kNotFound) i = (i + 1) & mask;
    slots[i] = Slot{id, static_cast<uint32_t>(h)};
  }
  slots_.swap(slots);
}

}  // namespace gnnav::dataset
