#include "gnnav/names/name_normalizer.h"

#include <unicode/normalizer2.h>
#include <unicode/uchar.h>
#include <unicode/unistr.h>
#include <unicode/utf8.h>

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <charconv>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <sstream>
#include <vector>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/string_order.h"
#include "gnnav/common/text_lines.h"
#include "wordnet_fields.h"

namespace gnnav::names {

namespace {

bool is_ascii(std::string_view s) {
  return std::all_of(s.begin(), s.end(), [](char c) { return static_cast<unsigned char>(c) < 0x80; });
}

// NFKC folds compatibility forms (full-width letters, ligatures, composed vs decomposed
// accents) so that equal-looking names are equal bytes.
std::string nfkc(std::string_view s) {
  UErrorCode status = U_ZERO_ERROR;
  const icu::Normalizer2* n = icu::Normalizer2::getNFKCInstance(status);
  if (U_FAILURE(status)) return std::string(s);
  icu::UnicodeString u = icu::UnicodeString::fromUTF8(icu::StringPiece(s.data(), static_cast<int32_t>(s.size())));
  icu::UnicodeString out = n->normalize(u, status);
  if (U_FAILURE(status)) return std::string(s);
  std::string r;
  out.toUTF8String(r);
  return r;
}

void append_utf8(std::string& out, UChar32 c) {
  char buf[4];
  int32_t len = 0;
  UBool error = false;
  U8_APPEND(reinterpret_cast<uint8_t*>(buf), len, 4, c, error);
  if (!error) out.append(buf, static_cast<size_t>(len));
}

std::string underscores(std::string s) {
  std::replace(s.begin(), s.end(), ' ', '_');
  return s;
}

}  // namespace

std::string clean_text(std::string_view raw, bool split_camel_case) {
  std::string normalized = is_ascii(raw) ? std::string(raw) : nfkc(raw);
  // Decode to code points once; the rules below look one character back and ahead.
  std::vector<UChar32> cps;
  cps.reserve(normalized.size());
  {
    int32_t i = 0, n = static_cast<int32_t>(normalized.size());
    const auto* s = reinterpret_cast<const uint8_t*>(normalized.data());
    while (i < n) {
      UChar32 c;
      U8_NEXT(s, i, n, c);
      cps.push_back(c < 0 ? 0xfffd : c);
    }
  }
  const bool camel = split_camel_case && !cps.empty() && u_isupper(cps[0]) &&
                     std::none_of(cps.begin(), cps.end(), [](UChar32 c) { return u_isUWhiteSpace(c); });
  // Map every character to a letter/digit, a kept joiner ('-' or '\''), a space, or nothing.
  std::vector<UChar32> mapped;
  mapped.reserve(cps.size() + 8);
  for (size_t i = 0; i < cps.size(); ++i) {
    UChar32 c = cps[i];
    if (camel && i > 0 && u_isupper(c)) {
      const UChar32 prev = cps[i - 1];
      const bool next_lower = i + 1 < cps.size() && u_islower(cps[i + 1]);
      if (u_islower(prev) || u_isdigit(prev) || (u_isupper(prev) && next_lower)) mapped.push_back(' ');
    }
    if (u_isalnum(c))
      mapped.push_back(u_tolower(c));
    else if (c == '-' || (c >= 0x2010 && c <= 0x2015) || c == 0x2212)
      mapped.push_back('-');
    else if (c == '\'' || c == 0x2019 || c == 0x2018)
      mapped.push_back('\'');
    else if (c == '.')
      continue;
    else if (u_getCombiningClass(c) != 0 || u_charType(c) == U_NON_SPACING_MARK)
      mapped.push_back(c);
    else
      mapped.push_back(' ');
  }
  std::string out;
  out.reserve(mapped.size());
  bool pending_space = false;
  for (size_t i = 0; i < mapped.size(); ++i) {
    UChar32 c = mapped[i];
    if (c == '-' || c == '\'') {
      // A joiner survives only between two word characters ("t-shirt", "men's").
      const bool left = i > 0 && mapped[i - 1] != ' ' && mapped[i - 1] != '-' && mapped[i - 1] != '\'';
      const bool right = i + 1 < mapped.size() && mapped[i + 1] != ' ' && mapped[i + 1] != '-' && mapped[i + 1] != '\'';
      if (!(left && right)) {
        pending_space = true;
        continue;
      }
    }
    if (c == ' ') {
      pending_space = true;
      continue;
    }
    if (pending_space && !out.empty()) out.push_back(' ');
    pending_space = false;
    append_utf8(out, c);
  }
  return out;
}

void AliasTable::add(std::string_view canonical, std::string_view alias, bool split_camel_case) {
  std::string c = clean_text(canonical, split_camel_case), a = clean_text(alias, split_camel_case);
  if (c.empty() || a.empty() || a == c) return;
  map_.emplace(std::move(a), std::move(c));
}

void AliasTable::load_text(std::string_view text, const std::string& name, bool split_camel_case) {
  for_each_line(text, [&](std::string_view line, size_t line_no) {
    if (line.empty() || line.front() == '#') return;
    if (line.find('\t') != std::string_view::npos) {
      size_t tab = line.find('\t');
      std::string_view alias = line.substr(0, tab), canonical = line.substr(tab + 1);
      if (canonical.find('\t') != std::string_view::npos || clean_text(canonical, split_camel_case).empty())
        throw Error(name + ": line " + std::to_string(line_no) + ": expected \"alias<TAB>category\"");
      add(canonical, alias, split_camel_case);
      return;
    }
    size_t comma = line.find(',');
    std::string_view canonical = line.substr(0, comma);
    if (clean_text(canonical, split_camel_case).empty())
      throw Error(name + ": line " + std::to_string(line_no) +
                  ", column 1: expected a canonical name before the first ','");
    while (comma != std::string_view::npos) {
      size_t next = line.find(',', comma + 1);
      add(canonical, line.substr(comma + 1, next == std::string_view::npos ? std::string_view::npos : next - comma - 1),
          split_camel_case);
      comma = next;
    }
  });
}

void AliasTable::load(const std::filesystem::path& path, bool split_camel_case) {
  load_text(read_whole_file(path), path.string(), split_camel_case);
}

const std::string* AliasTable::lookup(const std::string& cleaned) const {
  auto it = map_.find(cleaned);
  return it == map_.end() ? nullptr : &it->second;
}

namespace {
// Nouns that are plural in form but singular in meaning; WordNet would strip their "s".
constexpr std::array<std::string_view, 24> kPluraliaTantum = {
    "glasses",  "sunglasses", "eyeglasses", "pants",   "trousers", "jeans",      "shorts",     "scissors",
    "fries",    "clothes",    "tongs",      "pliers",  "goggles",  "binoculars", "headphones", "earphones",
    "leggings", "tights",     "pajamas",    "pyjamas", "overalls", "suspenders", "news",       "shears"};

// WordNet's noun detachment rules (morph.c), in its order: suffix -> replacement.
constexpr std::array<std::pair<std::string_view, std::string_view>, 8> kNounRules = {{{"s", ""},
                                                                                      {"ses", "s"},
                                                                                      {"xes", "x"},
                                                                                      {"zes", "z"},
                                                                                      {"ches", "ch"},
                                                                                      {"shes", "sh"},
                                                                                      {"men", "man"},
                                                                                      {"ies", "y"}}};

bool ends_with(const std::string& s, std::string_view suffix) {
  return s.size() >= suffix.size() && s.compare(s.size() - suffix.size(), suffix.size(), suffix) == 0;
}
}  // namespace

namespace {

// A whole file mapped read-only for the life of the process (WordNet's dictionary files are
// read by every normalisation, and the mapping is never unmapped).
std::string_view map_whole_file(const std::string& path) {
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) return {};
  struct stat st {};
  void* p = MAP_FAILED;
  if (::fstat(fd, &st) == 0 && st.st_size > 0)
    p = ::mmap(nullptr, static_cast<size_t>(st.st_size), PROT_READ, MAP_PRIVATE, fd, 0);
  ::close(fd);
  if (p == MAP_FAILED) return {};
  return {static_cast<const char*>(p), static_cast<size_t>(st.st_size)};
}

// Where each line of `text` starts.
std::vector<uint32_t> line_starts(std::string_view text) {
  std::vector<uint32_t> out;
  out.reserve(text.size() / 32);
  for (size_t i = 0; i < text.size();) {
    out.push_back(static_cast<uint32_t>(i));
    const void* nl = std::memchr(text.data() + i, '\n', text.size() - i);
    if (!nl) break;
    i = static_cast<size_t>(static_cast<const char*>(nl) - text.data()) + 1;
  }
  return out;
}

}  // namespace

WordNet::WordNet() {
  const char* env = std::getenv("WNSEARCHDIR");
  const std::string dir = env != nullptr ? env : "/usr/share/wordnet";
  std::string_view index = map_whole_file(dir + "/index.noun");
  const std::string_view exceptions = map_whole_file(dir + "/noun.exc");
  if (index.empty() || exceptions.empty())
    throw Error("WordNet: cannot open " + dir +
                "/index.noun and noun.exc (install Debian's wordnet-base, or set WNSEARCHDIR)");
  // The licence header's lines start with spaces; the sorted lemma lines follow.
  size_t start = 0;
  while (start < index.size() && index[start] == ' ') {
    const size_t nl = index.find('\n', start);
    start = nl == std::string_view::npos ? index.size() : nl + 1;
  }
  index_.index(index.substr(start));
  exceptions_.index(exceptions);
  if (index_.starts.size() < 1000 || index_.find("dog").empty())
    throw Error("WordNet: " + dir + "/index.noun looks empty or damaged");
  data_path_ = dir + "/data.noun";
  data_ = map_whole_file(data_path_);  // optional: only synset() needs it, and says so
}

namespace {

std::string_view first_word(std::string_view line) { return line.substr(0, line.find(' ')); }

}  // namespace

void WordNet::SortedLines::index(std::string_view file_text) {
  text = file_text;
  starts = line_starts(text);
  prefixes.resize(starts.size());
  for (size_t k = 0; k < starts.size(); ++k) prefixes[k] = order_prefix(first_word(text.substr(starts[k], 64)));
}

std::string_view WordNet::SortedLines::find(std::string_view key) const {
  auto line_at = [&](size_t k) {
    const size_t b = starts[k], e = k + 1 < starts.size() ? starts[k + 1] - 1 : text.size();
    return text.substr(b, e - b);
  };
  const uint64_t key_prefix = order_prefix(key);
  size_t lo = 0, hi = starts.size();
  while (lo < hi) {
    const size_t mid = lo + (hi - lo) / 2;
    bool less;  // the line's word before the key
    if (prefixes[mid] != key_prefix) {
      less = prefixes[mid] < key_prefix;
    } else {
      const std::string_view line = line_at(mid);
      const std::string_view word = first_word(line);
      if (word == key) return line;
      less = word < key;
    }
    if (less)
      lo = mid + 1;
    else
      hi = mid;
  }
  return {};
}

const WordNet& WordNet::instance() {
  static const WordNet* wn = new WordNet();  // never destroyed: the files stay mapped
  return *wn;
}

int WordNet::tagged_count(const std::string& lemma) const {
  // "lemma pos synset_cnt p_cnt [ptr_symbol]{p_cnt} sense_cnt tagsense_cnt offsets..."
  const std::string_view line = index_.find(lemma);
  if (line.empty()) return -1;
  const std::vector<std::string_view> f = wordnet_fields(line);
  auto number = [&](size_t k) {
    int v = -1;
    if (k < f.size()) std::from_chars(f[k].data(), f[k].data() + f[k].size(), v);
    return v;
  };
  const int pointers = number(3);
  return pointers < 0 ? -1 : std::max(-1, number(5 + static_cast<size_t>(pointers)));
}

namespace {

// noun.exc's line "inflected base [base...]": the first base, the one morphy returns first.
std::string first_base(std::string_view line) {
  const size_t sp = line.find(' ');
  if (sp == std::string_view::npos) return "";
  const std::string_view rest = line.substr(sp + 1);
  return std::string(rest.substr(0, rest.find(' ')));
}

}  // namespace

std::string WordNet::base_form(const std::string& word) const {
  if (word.find('_') != std::string::npos) {
    // A collocation: the exception list first, then every word through morphy, and the result
    // counts only if WordNet has it (as morphstr does for nouns).
    if (const std::string e = first_base(exceptions_.find(word)); !e.empty()) return e;
    std::string out, part;
    bool changed = false;
    std::istringstream words(word);
    while (std::getline(words, part, '_')) {
      std::string b = base_form(part);
      if (!b.empty()) changed = true;
      out += (out.empty() ? "" : "_") + (b.empty() ? part : b);
    }
    return changed && is_noun(out) ? out : "";
  }
  if (const std::string e = first_base(exceptions_.find(word)); !e.empty()) return e == word ? "" : e;
  if (ends_with(word, "ful")) {
    // "boxesful" -> "boxful": the base of what precedes "ful".
    std::string b = base_form(word.substr(0, word.size() - 3));
    return b.empty() ? "" : b + "ful";
  }
  if (ends_with(word, "ss") || word.size() <= 2) return "";
  for (const auto& [suffix, replacement] : kNounRules) {
    if (!ends_with(word, suffix)) continue;
    std::string candidate = word.substr(0, word.size() - suffix.size()) + std::string(replacement);
    if (is_noun(candidate)) return candidate;
  }
  return "";
}

std::string WordNet::singular(const std::string& phrase) const {
  if (phrase.empty() || phrase.size() > 250 || !is_ascii(phrase)) return phrase;
  size_t last_space = phrase.rfind(' ');
  std::string last = last_space == std::string::npos ? phrase : phrase.substr(last_space + 1);
  if (std::find(kPluraliaTantum.begin(), kPluraliaTantum.end(), last) != kPluraliaTantum.end()) return phrase;
  auto morph = [this](const std::string& w) { return base_form(w); };
  if (last_space != std::string::npos) {
    // A collocation WordNet knows ("french fries") stays; one it can inflect ("tree trunks")
    // goes through it whole; otherwise only the head noun, the last word, is inflected.
    const std::string whole = underscores(phrase);
    if (tagged_count(whole) >= 0) return phrase;
    std::string m = morph(whole);
    if (!m.empty() && m != whole) {
      std::replace(m.begin(), m.end(), '_', ' ');
      return m;
    }
  }
  std::string base = morph(last);
  if (base.empty() || base == last) return phrase;
  // A plural that is also a noun of its own keeps its form when it is the commoner sense in
  // WordNet's tagged corpus ("species" vs "specie"), and is inflected otherwise ("shoes").
  int own = tagged_count(last);
  if (own >= 0 && own > tagged_count(base)) return phrase;
  return last_space == std::string::npos ? base : phrase.substr(0, last_space + 1) + base;
}

std::string WordNet::join_compound(const std::string& phrase) const {
  size_t space = phrase.find(' ');
  if (space == std::string::npos || phrase.find(' ', space + 1) != std::string::npos) return phrase;
  std::string joined = phrase.substr(0, space) + phrase.substr(space + 1);
  if (is_noun(joined) && !is_noun(underscores(phrase))) return joined;
  return phrase;
}

NameNormalizer::NameNormalizer(const AliasTable* aliases, NameNormalizerOptions options)
    : aliases_(aliases), options_(options) {}

std::string NameNormalizer::canonical(std::string_view raw) const {
  std::string s = clean_text(raw, options_.split_camel_case);
  if (s.empty()) return s;
  if (aliases_ != nullptr) {
    if (const std::string* c = aliases_->lookup(s)) return *c;
  }
  if (options_.singularize) s = WordNet::instance().singular(s);
  if (options_.join_compounds) s = WordNet::instance().join_compound(s);
  if (aliases_ != nullptr) {
    if (const std::string* c = aliases_->lookup(s)) return *c;
  }
  return s;
}

}  // namespace gnnav::names
