#pragma once
// The space-separated fields of a line of WordNet's dictionary files (wndb(5)), shared by the
// index lookups (name_normalizer.cpp) and the synset reader (wordnet_synsets.cpp).
#include <algorithm>
#include <string_view>
#include <vector>

namespace gnnav::names {

inline std::vector<std::string_view> wordnet_fields(std::string_view line) {
  std::vector<std::string_view> f;
  for (size_t i = 0; i < line.size();) {
    const size_t j = std::min(line.find(' ', i), line.size());
    if (j > i) f.push_back(line.substr(i, j - i));
    i = j + 1;
  }
  return f;
}

}  // namespace gnnav::names
