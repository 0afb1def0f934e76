#pragma once
// Sorting by string through 8-byte prefixes: most comparisons become one integer compare, where
// a string compare was a call to memcmp and two loads from wherever the strings live (sorting
// the 36,000 category names of a full-scale build by name took 40 ms that way).
#include <algorithm>
#include <cstdint>
#include <string_view>
#include <utility>
#include <vector>

namespace gnnav {

// The first 8 bytes of `s`, big-endian, zero-padded. For strings a and b, prefix(a) < prefix(b)
// implies a < b as their bytes compare: a shorter string's padding orders it before its
// extensions. Equal prefixes decide nothing (a NUL byte reads as padding): compare the strings.
inline uint64_t order_prefix(std::string_view s) {
  uint64_t p = 0;
  for (size_t i = 0; i < 8; ++i) p = p << 8 | (i < s.size() ? static_cast<unsigned char>(s[i]) : 0u);
  return p;
}

// Sorts `ids` by name_of(id) (a string_view), as sorting by the strings themselves would.
template <class NameOf>
void sort_by_name(std::vector<uint32_t>& ids, NameOf&& name_of) {
  std::vector<std::pair<uint64_t, uint32_t>> keyed(ids.size());
  for (size_t i = 0; i < ids.size(); ++i) keyed[i] = {order_prefix(name_of(ids[i])), ids[i]};
  std::sort(keyed.begin(), keyed.end(), [&](const auto& a, const auto& b) {
    if (a.first != b.first) return a.first < b.first;
    return name_of(a.second) < name_of(b.second);
  });
  for (size_t i = 0; i < ids.size(); ++i) ids[i] = keyed[i].second;
}

}  // namespace gnnav
