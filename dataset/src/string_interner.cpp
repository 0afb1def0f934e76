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

uint32_t StringInterner::intern(std::string_view s, uint64_t occurrences) {
  if (s.size() > kInlineBytes) return intern_in_table(s, occurrences);
  uint64_t w[3] = {0, 0, 0};
  std::memcpy(w, s.data(), s.size());
  // The words are already the string; one multiply-shift of their mix picks the line.
  const uint64_t mix =
      (w[0] ^ (w[1] * 0x9e3779b97f4a7c15ull) ^ (w[2] * 0xc2b2ae3d27d4eb4full) ^ s.size()) * 0xff51afd7ed558ccdull;
  CacheLine& line = cache_[mix >> (64 - kCacheBits)];
  if (line.size == s.size() && line.words[0] == w[0] && line.words[1] == w[1] && line.words[2] == w[2]) {
    counts_[line.id] += occurrences;
    return line.id;
  }
  const uint32_t id = intern_in_table(s, occurrences);
  line = CacheLine{{w[0], w[1], w[2]}, static_cast<uint32_t>(s.size()), id};
  return id;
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
