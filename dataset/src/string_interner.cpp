#include "gnnav/dataset/string_interner.h"

#include <cstring>

namespace gnnav::dataset {

StringInterner::StringInterner() : offsets_{0}, slots_(1024, kNotFound), slot_hash_(1024, 0) {}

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
    uint32_t id = slots_[i];
    if (id == kNotFound) return kNotFound;
    if (slot_hash_[i] == static_cast<uint32_t>(h) && str(id) == s) return id;
  }
}

uint32_t StringInterner::intern(std::string_view s, uint64_t occurrences) {
  uint64_t h = hash(s);
  size_t mask = slots_.size() - 1;
  for (size_t i = h & mask;; i = (i + 1) & mask) {
    uint32_t id = slots_[i];
    if (id == kNotFound) {
      id = size();
      arena_.append(s);
      offsets_.push_back(arena_.size());
      counts_.push_back(occurrences);
      slots_[i] = id;
      slot_hash_[i] = static_cast<uint32_t>(h);
      if (static_cast<size_t>(size()) * 2 > slots_.size()) grow();
      return id;
    }
    if (slot_hash_[i] == static_cast<uint32_t>(h) && str(id) == s) {
      counts_[id] += occurrences;
      return id;
    }
  }
}

void StringInterner::grow() {
  std::vector<uint32_t> slots(slots_.size() * 2, kNotFound);
  std::vector<uint32_t> hashes(slots.size(), 0);
  size_t mask = slots.size() - 1;
  for (uint32_t id = 0; id < size(); ++id) {
    uint64_t h = hash(str(id));
    size_t i = h & mask;
    while (slots[i] != kNotFound) i = (i + 1) & mask;
    slots[i] = id;
    hashes[i] = static_cast<uint32_t>(h);
  }
  slots_.swap(slots);
  slot_hash_.swap(hashes);
}

}  // namespace gnnav::dataset
