// WordNet's noun synsets: the lemma's offsets from index.noun, the synset lines of data.noun.
// The formats are WordNet's wndb(5):
//   index.noun: lemma pos synset_cnt p_cnt [ptr_symbol]{p_cnt} sense_cnt tagsense_cnt offset{synset_cnt}
//   data.noun:  offset lex_filenum ss_type w_cnt(hex) [word lex_id(hex)]{w_cnt} p_cnt
//               [ptr_symbol offset pos source/target]{p_cnt} | gloss
#include <algorithm>
#include <charconv>
#include <string>
#include <string_view>
#include <vector>

#include "gnnav/common/error.h"
#include "gnnav/names/name_normalizer.h"
#include "wordnet_fields.h"

namespace gnnav::names {
namespace {

// A field as a number in `base`; false when it is not one.
template <class T>
bool parse_number(std::string_view s, T& out, int base = 10) {
  const auto r = std::from_chars(s.data(), s.data() + s.size(), out, base);
  return r.ec == std::errc() && r.ptr == s.data() + s.size();
}

}  // namespace

std::vector<uint32_t> WordNet::noun_synsets(const std::string& lemma) const {
  std::string key = lemma;
  std::replace(key.begin(), key.end(), ' ', '_');
  const auto f = wordnet_fields(index_.find(key));
  size_t synsets = 0, pointers = 0;
  if (f.size() < 4 || !parse_number(f[2], synsets) || !parse_number(f[3], pointers)) return {};
  const size_t first = 4 + pointers + 2;  // after the pointer symbols, sense_cnt and tagsense_cnt
  std::vector<uint32_t> out;
  for (size_t k = first; k < f.size() && out.size() < synsets; ++k) {
    uint32_t offset = 0;
    if (parse_number(f[k], offset)) out.push_back(offset);
  }
  return out;
}

NounSynset WordNet::synset(uint32_t offset) const {
  auto bad = [&](const char* what) {
    return Error("WordNet: " + data_path_ + ": byte " + std::to_string(offset) + ": " + what);
  };
  if (data_.empty())
    throw Error("WordNet: cannot open " + data_path_ + " (install Debian's wordnet-base, or set WNSEARCHDIR)");
  if (offset >= data_.size() || (offset > 0 && data_[offset - 1] != '\n')) throw bad("no synset line starts there");
  std::string_view line = data_.substr(offset, data_.find('\n', offset) - offset);
  const size_t bar = line.find(" | ");
  NounSynset s;
  s.offset = offset;
  if (bar != std::string_view::npos) s.gloss = std::string(line.substr(bar + 3));
  const auto f = wordnet_fields(line.substr(0, bar));
  uint32_t own = 0;
  size_t words = 0, pointers = 0;
  if (f.size() < 5 || !parse_number(f[0], own) || own != offset || !parse_number(f[3], words, 16))
    throw bad("expected a noun synset line");
  size_t k = 4;
  for (size_t w = 0; w < words && k + 1 < f.size(); ++w, k += 2) s.lemmas.emplace_back(f[k]);
  if (k >= f.size() || !parse_number(f[k], pointers)) throw bad("expected the pointer count after the words");
  for (size_t p = 0; p < pointers && k + 4 < f.size(); ++p) {
    const std::string_view symbol = f[k + 1], pos = f[k + 3];
    uint32_t target = 0;
    if (!parse_number(f[k + 2], target)) throw bad("expected a pointer's synset offset");
    if (pos == "n") {
      if (symbol == "@" || symbol == "@i")
        s.hypernyms.push_back(target);
      else if (symbol == "#p")
        s.part_of.push_back(target);
    }
    k += 4;
  }
  return s;
}

bool WordNet::reaches(uint32_t from, const std::unordered_set<uint32_t>& kinds) const {
  std::vector<uint32_t> frontier = {from};
  for (int depth = 0; depth < 20 && !frontier.empty(); ++depth) {
    std::vector<uint32_t> next;
    for (uint32_t s : frontier) {
      if (kinds.count(s)) return true;
      for (uint32_t h : synset(s).hypernyms) next.push_back(h);
    }
    frontier.swap(next);
  }
  return false;
}

}  // namespace gnnav::names
