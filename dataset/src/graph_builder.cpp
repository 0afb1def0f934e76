#include "gnnav/dataset/graph_builder.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <future>
#include <set>
#include <thread>
#include <unordered_map>
#include <utility>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/common/string_order.h"
#include "gnnav/common/text_lines.h"
#include "gnnav/dataset/byte_source.h"
#include "gnnav/dataset/category_merge.h"
#include "gnnav/dataset/count_table_reader.h"
#include "gnnav/dataset/link_split.h"
#include "gnnav/dataset/predicates.h"
#include "raw_forms.h"

namespace gnnav::dataset {

namespace {

using Clock = std::chrono::steady_clock;
constexpr uint32_t kEmpty = 0xffffffffu;            // the name cleans to nothing
constexpr uint32_t kOutOfVocabulary = 0xfffffffeu;  // not in --vocab
constexpr uint32_t kNotCounted = 0xfffffffdu;       // predicate outside the selection

// A (pair, predicate) key: a (24 bits) < b (24 bits), predicate (16 bits). Sorting keys sorts
// by pair first, which is the order edges are built in.
constexpr uint64_t kMaxCategories = 1u << 24, kMaxPredicates = 1u << 16;
uint64_t pack(uint32_t a, uint32_t b, uint32_t p) {
  if (a > b) std::swap(a, b);
  return (static_cast<uint64_t>(a) << 40) | (static_cast<uint64_t>(b) << 16) | p;
}
uint32_t key_a(uint64_t k) { return static_cast<uint32_t>(k >> 40); }
uint32_t key_b(uint64_t k) { return static_cast<uint32_t>((k >> 16) & 0xffffff); }
uint32_t key_p(uint64_t k) { return static_cast<uint32_t>(k & 0xffff); }

struct KeyCount {
  uint64_t key, count;
  uint64_t forward = 0;  // of count, how many had key_a as the subject
};

// The key of (a, b, p) with the forward part of `kc` carried over (flipped when a > b).
KeyCount rekeyed(uint32_t a, uint32_t b, uint32_t p, const KeyCount& kc) {
  return KeyCount{pack(a, b, p), kc.count, a < b ? kc.forward : kc.count - kc.forward};
}

int bits_for(uint64_t max_value) { return max_value == 0 ? 0 : 64 - __builtin_clzll(max_value); }
uint64_t low_mask(int bits) { return bits == 0 ? 0 : ~uint64_t{0} >> (64 - bits); }

// A key's fields (a, b, p) and `low_bits` more below them, packed tight: each field as wide as
// its largest value needs, so the order is the packed keys' (a, then b, then p, then the low
// bits) in fewer bits. A full-scale VG source's keys (35,809 categories, 27,058 predicates)
// need 47 of the 64.
struct TightLayout {
  int b_bits = 0, p_bits = 0, low_bits = 0, bits = 0;

  // From the OR of every key's a, b and p (as wide as the largest of each).
  TightLayout(uint64_t a_or, uint64_t b_or, uint64_t p_or, int low)
      : b_bits(bits_for(b_or)), p_bits(bits_for(p_or)), low_bits(low), bits(bits_for(a_or) + b_bits + p_bits + low) {}

  uint64_t tight(uint64_t a, uint64_t b, uint64_t p, uint64_t low) const {
    return (((a << b_bits | b) << p_bits | p) << low_bits) | low;
  }
  uint32_t a(uint64_t t) const { return static_cast<uint32_t>(t >> (low_bits + p_bits + b_bits)); }
  uint32_t b(uint64_t t) const { return static_cast<uint32_t>((t >> (low_bits + p_bits)) & low_mask(b_bits)); }
  uint32_t p(uint64_t t) const { return static_cast<uint32_t>((t >> low_bits) & low_mask(p_bits)); }
  uint64_t low(uint64_t t) const { return t & low_mask(low_bits); }
};

// fn(k) for k in [0, parts), on threads of their own but for part 0, which runs here.
template <class Fn>
void on_threads(size_t parts, Fn fn) {
  std::vector<std::thread> pool;
  for (size_t k = 1; k < parts; ++k) pool.emplace_back(fn, k);
  fn(0);
  for (auto& t : pool) t.join();
}

// LSD radix sort of `v` by the low `bits` bits of key_of(x): a few linear passes instead of an
// O(n log n) comparison sort over millions. As few passes as digits of at most 16 bits allow,
// the digits balanced (47 bits: three of 16): one pass fewer there than 12-bit digits, and the
// 65,536 counters still fit in the core's cache. A pass is skipped where all keys share its
// digit. On `threads` threads each pass counts and scatters contiguous parts of `v`, part k's
// keys of a digit placed after part k-1's: stable, so the same order as on one.
template <class T, class KeyOf>
void radix_sort_by(std::vector<T>& v, int bits, KeyOf key_of, size_t threads = 1) {
  const int passes = (bits + 15) / 16;
  if (passes == 0) return;
  const int digit_bits = (bits + passes - 1) / passes;
  const size_t buckets = size_t{1} << digit_bits, n = v.size();
  threads = std::clamp<size_t>(n >> 18, 1, threads);  // a part of at least 256k keys
  std::vector<size_t> count(threads * buckets);
  std::vector<T> tmp(n);
  for (int d = 0; d < passes; ++d) {
    const auto digit = [&](const T& x) { return (key_of(x) >> (d * digit_bits)) & (buckets - 1); };
    on_threads(threads, [&](size_t k) {
      size_t* c = count.data() + k * buckets;
      std::fill(c, c + buckets, 0);
      for (size_t i = n * k / threads; i < n * (k + 1) / threads; ++i) ++c[digit(v[i])];
    });
    bool one_digit = false;
    for (size_t b = 0, sum = 0; b < buckets; ++b) {
      const size_t before = sum;
      for (size_t k = 0; k < threads; ++k) sum += std::exchange(count[k * buckets + b], sum);
      one_digit = one_digit || sum - before == n;
    }
    if (one_digit) continue;
    on_threads(threads, [&](size_t k) {
      size_t* c = count.data() + k * buckets;
      for (size_t i = n * k / threads; i < n * (k + 1) / threads; ++i) tmp[c[digit(v[i])]++] = v[i];
    });
    v.swap(tmp);
  }
}

// Sorts keys by their packed key, through their tight form.
void radix_sort(std::vector<KeyCount>& v, size_t threads = 1) {
  uint64_t a = 0, b = 0, p = 0;
  for (const KeyCount& x : v) a |= key_a(x.key), b |= key_b(x.key), p |= key_p(x.key);
  const TightLayout layout(a, b, p, 0);
  for (KeyCount& x : v) x.key = layout.tight(key_a(x.key), key_b(x.key), key_p(x.key), 0);
  radix_sort_by(
      v, layout.bits, [](const KeyCount& x) { return x.key; }, threads);
  for (KeyCount& x : v) x.key = pack(layout.a(x.key), layout.b(x.key), layout.p(x.key));
}

// A relationship counted once, as one word: the pair key's fields (a < 2^23) and, in the lowest
// bit, whether a is the subject. A source's rows are sorted as these 8-byte words, a third of
// the bytes a 24-byte KeyCount moves, and become KeyCounts once summed.
struct RowWord {
  static constexpr uint32_t kMaxA = 1u << 23;
  static uint64_t of(uint32_t s, uint32_t o, uint32_t p) {
    const uint32_t a = std::min(s, o), b = std::max(s, o);
    return (static_cast<uint64_t>(a) << 41) | (static_cast<uint64_t>(b) << 17) | (static_cast<uint64_t>(p) << 1) |
           (s < o ? 1 : 0);
  }
  static uint32_t a(uint64_t w) { return static_cast<uint32_t>(w >> 41); }
  static uint32_t b(uint64_t w) { return static_cast<uint32_t>((w >> 17) & 0xffffff); }
  static uint32_t p(uint64_t w) { return static_cast<uint32_t>((w >> 1) & 0xffff); }
};

// The row words sorted and summed: one KeyCount a key, in key order.
std::vector<KeyCount> sum_row_words(std::vector<uint64_t>& words) {
  uint64_t a = 0, b = 0, p = 0;
  for (uint64_t w : words) a |= RowWord::a(w), b |= RowWord::b(w), p |= RowWord::p(w);
  const TightLayout layout(a, b, p, 1);
  for (uint64_t& w : words) w = layout.tight(RowWord::a(w), RowWord::b(w), RowWord::p(w), w & 1);
  radix_sort_by(words, layout.bits, [](uint64_t w) { return w; });
  std::vector<KeyCount> out;
  out.reserve(words.size());  // at most one key a word; the pages not written are never touched
  for (size_t i = 0; i < words.size();) {
    const uint64_t key = words[i] >> 1;
    KeyCount kc{pack(layout.a(words[i]), layout.b(words[i]), layout.p(words[i])), 0, 0};
    for (; i < words.size() && words[i] >> 1 == key; ++i) ++kc.count, kc.forward += layout.low(words[i]);
    out.push_back(kc);
  }
  return out;
}

// Sums equal neighbours of sorted keys into one.
void sum_equal_neighbours(std::vector<KeyCount>& v) {
  size_t out = 0;
  for (size_t i = 0; i < v.size(); ++i) {
    if (out > 0 && v[out - 1].key == v[i].key)
      v[out - 1].count += v[i].count, v[out - 1].forward += v[i].forward;
    else
      v[out++] = v[i];
  }
  v.resize(out);
}

// Two runs of sorted keys, each with no key twice, merged into `out` with equal keys summed (the
// first run's element first, as std::merge puts it); returns the end of what was written.
KeyCount* merge_summing(const KeyCount* a, const KeyCount* a_end, const KeyCount* b, const KeyCount* b_end,
                        KeyCount* out) {
  while (a != a_end && b != b_end) {
    if (a->key < b->key) {
      *out++ = *a++;
    } else if (b->key < a->key) {
      *out++ = *b++;
    } else {
      *out = *a++;
      out->count += b->count, out->forward += b->forward;
      ++out, ++b;
    }
  }
  out = std::copy(a, a_end, out);
  return std::copy(b, b_end, out);
}

// Sorted, summed keys and `more` (the same) in one, summed: the same as sorting and summing both.
void merge_keys(std::vector<KeyCount>& into, std::vector<KeyCount>&& more, size_t threads) {
  if (more.empty()) return;
  if (into.empty()) {
    into = std::move(more);
    return;
  }
  // On `threads` threads, part k takes the keys from into's k-th split key up to the next one's,
  // from both runs, so no key is summed across parts; the parts' outputs are then closed up.
  const size_t parts = std::clamp<size_t>((into.size() + more.size()) >> 18, 1, threads);
  std::vector<size_t> a(parts + 1), b(parts + 1);
  for (size_t k = 0; k <= parts; ++k) {
    a[k] = into.size() * k / parts;
    b[k] = k == parts
               ? more.size()
               : static_cast<size_t>(std::lower_bound(more.begin(), more.end(), into[a[k]].key,
                                                      [](const KeyCount& x, uint64_t key) { return x.key < key; }) -
                                     more.begin());
  }
  b[0] = 0;
  std::vector<KeyCount> keys(into.size() + more.size());
  std::vector<KeyCount*> ends(parts);
  on_threads(parts, [&](size_t k) {
    ends[k] = merge_summing(into.data() + a[k], into.data() + a[k + 1], more.data() + b[k], more.data() + b[k + 1],
                            keys.data() + a[k] + b[k]);
  });
  KeyCount* end = ends[0];
  for (size_t k = 1; k < parts; ++k) end = std::copy(keys.data() + a[k] + b[k], ends[k], end);
  keys.resize(static_cast<size_t>(end - keys.data()));
  into.swap(keys);
}

// Sorts and sums equal keys.
void sort_and_sum(std::vector<KeyCount>& v) {
  radix_sort(v);
  sum_equal_neighbours(v);
}

std::set<std::string> read_vocabulary(const std::string& path, const names::NameNormalizer& normalizer) {
  std::set<std::string> vocab;
  for_each_line(read_whole_file(path), [&](std::string_view line, size_t) {
    if (line.empty() || line[0] == '#') return;
    std::string c = normalizer.canonical(line);
    if (!c.empty()) vocab.insert(c);
  });
  if (vocab.empty()) throw Error(path + ": no categories listed (one per line expected)");
  return vocab;
}

// The canonical forms of the strings of an interner that a cache did not hold, by string id.
struct NewForms {
  std::vector<uint32_t> ids;       // ascending
  std::vector<std::string> forms;  // forms[j] is ids[j]'s
  size_t next = 0;

  // The form of string `i`, asked for in ascending order of the ids that have one.
  std::string take(uint32_t i) {
    if (next >= ids.size() || ids[next] != i) throw Error("internal: a canonical form asked for out of order");
    return std::move(forms[next++]);
  }
};

// The canonical forms of the strings of `raw` that `seen` does not hold, worked out on up to
// `threads` threads (canonical() must be safe to call at once: the normalisers are const, and
// WordNet's maps read-only).
template <class Canonical>
NewForms new_forms(const StringInterner& raw, const RawForms& seen, size_t threads, Canonical canonical) {
  NewForms out;
  for (uint32_t i = 0; i < raw.size(); ++i)
    if (!seen.contains(raw.str(i))) out.ids.push_back(i);
  out.forms.resize(out.ids.size());
  threads = std::clamp<size_t>(out.ids.size() / 4096, 1, threads);
  on_threads(threads, [&](size_t k) {
    for (size_t j = out.ids.size() * k / threads; j < out.ids.size() * (k + 1) / threads; ++j)
      out.forms[j] = canonical(raw.str(out.ids[j]));
  });
  return out;
}

// Global category and predicate dictionaries shared by all sources, plus what the reports need
// (which raw strings merged where).
class Vocabulary {
 public:
  Vocabulary(const names::NameNormalizer& names, const PredicateNormalizer& preds, const PredicateSelection& selection,
             const std::set<std::string>* restrict_to)
      : names_(names), preds_(preds), selection_(selection), restrict_to_(restrict_to) {}

  uint32_t category(std::string_view raw, uint64_t occurrences) {
    return category(raw, occurrences, [&] { return names_.canonical(raw); });
  }

  // category(names.str(i), names.count(i)) for every i, in order (so the same ids), with the
  // new names' canonical forms worked out on `threads` threads first: at full scale the 40,000
  // names' WordNet lookups were a tenth of a build, on one core.
  std::vector<uint32_t> categories(const StringInterner& names, size_t threads) {
    names_seen_.reserve(names_seen_.size() + names.size());
    NewForms forms = new_forms(names, names_seen_, threads, [this](std::string_view s) { return names_.canonical(s); });
    std::vector<uint32_t> ids(names.size());
    for (uint32_t i = 0; i < names.size(); ++i)
      ids[i] = category(names.str(i), names.count(i), [&] { return forms.take(i); });
    return ids;
  }

  // predicate(preds.str(i), preds.count(i)) for every i, in order, the new forms worked out on
  // `threads` threads first, as categories() does.
  std::vector<uint32_t> predicates(const StringInterner& preds, size_t threads) {
    preds_seen_.reserve(preds_seen_.size() + preds.size());
    NewForms forms = new_forms(preds, preds_seen_, threads, [this](std::string_view s) { return preds_.canonical(s); });
    std::vector<uint32_t> ids(preds.size());
    for (uint32_t i = 0; i < preds.size(); ++i)
      ids[i] = predicate(preds.str(i), preds.count(i), [&] { return forms.take(i); });
    return ids;
  }

  // Synset mode: the synset string is the category; the raw name is still reported under it.
  uint32_t synset_category(std::string_view synset, std::string_view raw, uint64_t occurrences) {
    uint32_t id = category_id(std::string(synset));
    if (id < kOutOfVocabulary) report_.add(id, raw, occurrences);
    return id;
  }

  // A canonical predicate's id, kEmpty, or kNotCounted.
  uint32_t predicate(std::string_view raw, uint64_t occurrences) {
    return predicate(raw, occurrences, [&] { return preds_.canonical(raw); });
  }

  // Pair tables carry no predicate: they count under "(any)", whatever the selection.
  uint32_t any_predicate() { return predicate_ids_.intern("(any)"); }

  // The raw names of `from` are reported under `to` from now on (same_thing_merges).
  void merge_raw_names(uint32_t from, uint32_t to) { report_.merge(from, to, num_categories()); }

  // After the last string is met and the last merge: groups the raw forms for the reports.
  void index_raw_forms() {
    names_seen_.index(num_categories());
    preds_seen_.index(num_predicates());
    report_.index();
  }
  // The raw names reported under category `id`, or the raw forms of predicate `id`, most
  // frequent first (after index_raw_forms()).
  void raw_names(uint32_t id, std::vector<RawCount>& out) const { report_.list(names_seen_, id, out); }
  void raw_predicates(uint32_t id, std::vector<RawCount>& out) const {
    out.clear();
    preds_seen_.append_listed(id, out);
    sort_for_report(out);
  }

  uint32_t num_categories() const { return category_ids_.size(); }
  uint32_t num_predicates() const { return predicate_ids_.size(); }
  std::string_view category_name(uint32_t id) const { return category_ids_.str(id); }
  std::string_view predicate_name(uint32_t id) const { return predicate_ids_.str(id); }
  bool spatial(uint32_t pred) const { return selection_.is_spatial(std::string(predicate_ids_.str(pred))); }
  uint64_t distinct_raw_names() const { return names_seen_.size(); }
  uint64_t distinct_raw_predicates() const { return preds_seen_.size(); }

 private:
  // The id of `raw`, from the cache or from canonical(), counting its occurrences.
  template <class Canonical>
  uint32_t predicate(std::string_view raw, uint64_t occurrences, Canonical&& canonical) {
    return preds_seen_.id_of(raw, occurrences, [&] {
      const std::string c = canonical();
      return c.empty() ? kEmpty : !selection_.counts(c) ? kNotCounted : predicate_ids_.intern(c);
    });
  }

  // The id of `raw`, from the cache or from category_id(canonical()), counting its occurrences.
  template <class Canonical>
  uint32_t category(std::string_view raw, uint64_t occurrences, Canonical&& canonical) {
    return names_seen_.id_of(raw, occurrences, [&] { return category_id(canonical()); });
  }

  uint32_t category_id(const std::string& canonical) {
    if (canonical.empty()) return kEmpty;
    if (restrict_to_ != nullptr && restrict_to_->count(canonical) == 0) return kOutOfVocabulary;
    uint32_t id = category_ids_.intern(canonical);
    if (id >= kMaxCategories) throw Error("more than 16.7 million categories: not supported");
    return id;
  }

  const names::NameNormalizer& names_;
  const PredicateNormalizer& preds_;
  const PredicateSelection& selection_;
  const std::set<std::string>* restrict_to_;
  StringInterner category_ids_, predicate_ids_;
  RawForms names_seen_, preds_seen_;  // the raw strings met, and the ids they got
  RawNameReport report_;
};

// What one source contributes: counts per (pair, predicate) key and per category.
struct SourceCounts {
  std::vector<KeyCount> keys;
  std::vector<uint64_t> frequency;  // indexed by global category id
};

class Counter {
 public:
  Counter(GraphBuildSummary& summary, size_t expected_rows) : summary_(summary) {
    row_words_.reserve(expected_rows);  // growing a vector by doubling costs page faults
  }

  // Counts one relationship with multiplicity `n` between two categories (ids or markers).
  void add(uint32_t s, uint32_t o, uint32_t p, uint64_t n) {
    if (s == kEmpty || o == kEmpty) {
      summary_.skipped.add(SkipReason::kEmptyName, n);
      return;
    }
    if (s == kOutOfVocabulary || o == kOutOfVocabulary) {
      summary_.excluded_vocabulary += n;
      return;
    }
    if (p == kEmpty) {
      summary_.skipped.add(SkipReason::kEmptyPredicate, n);
      return;
    }
    const uint32_t hi = std::max(s, o);
    if (hi >= out_.frequency.size()) out_.frequency.resize(hi + 1, 0);
    out_.frequency[s] += n;
    out_.frequency[o] += n;
    if (p == kNotCounted) {
      summary_.excluded_predicate += n;
      return;
    }
    if (s == o) {
      summary_.excluded_self_pair += n;
      return;
    }
    if (p >= kMaxPredicates) throw Error("more than 65,536 distinct counted predicates: not supported");
    if (n == 1 && std::min(s, o) < RowWord::kMaxA)
      row_words_.push_back(RowWord::of(s, o, p));
    else
      out_.keys.push_back(KeyCount{pack(s, o, p), n, s < o ? n : 0});
    summary_.counted += n;
  }

  SourceCounts finish() {
    sort_and_sum(out_.keys);
    merge_keys(out_.keys, sum_row_words(row_words_), 1);
    row_words_ = {};
    return std::move(out_);
  }

  // Adds `part`, what another Counter finished (sorted and summed keys), into `into`, another
  // finished one. Integer sums do not depend on the order, so the result is that of one Counter
  // over both's rows.
  static void merge(SourceCounts& into, SourceCounts&& part, size_t threads) {
    merge_keys(into.keys, std::move(part.keys), threads);
    if (part.frequency.size() > into.frequency.size()) into.frequency.resize(part.frequency.size(), 0);
    for (size_t c = 0; c < part.frequency.size(); ++c) into.frequency[c] += part.frequency[c];
  }

 private:
  GraphBuildSummary& summary_;
  SourceCounts out_;                 // keys counted n > 1 times at once, or with large ids
  std::vector<uint64_t> row_words_;  // the rest, one RowWord a relationship
};

// One piece of the rows, counted on its own: its share of the summary and its counts.
struct CountPiece {
  GraphBuildSummary summary;
  SourceCounts counts;
};

// The rows' pair counts (name ids already mapped to categories), counted in `pieces`
// contiguous parts on threads of their own, each sorted and summed, then merged: the same
// keys, sums and summary as one Counter over all the rows. At full scale the counting and its
// radix sort were a quarter of the serial work after the parallel parse.
SourceCounts count_rows_in_pieces(const std::vector<RawRelationship>& rows, const std::vector<uint32_t>& name_cat,
                                  const std::vector<uint32_t>& pred_id, size_t pieces, GraphBuildSummary& summary) {
  std::vector<CountPiece> part(pieces);
  on_threads(pieces, [&](size_t k) {
    const size_t begin = rows.size() * k / pieces, end = rows.size() * (k + 1) / pieces;
    Counter counter(part[k].summary, end - begin);
    for (size_t i = begin; i < end; ++i)
      counter.add(name_cat[rows[i].subject], name_cat[rows[i].object], pred_id[rows[i].predicate], 1);
    part[k].counts = counter.finish();
  });
  for (size_t k = 1; k < pieces; ++k) Counter::merge(part[0].counts, std::move(part[k].counts), pieces);
  for (const CountPiece& p : part) {
    summary.skipped.merge(p.summary.skipped);
    summary.excluded_vocabulary += p.summary.excluded_vocabulary;
    summary.excluded_predicate += p.summary.excluded_predicate;
    summary.excluded_self_pair += p.summary.excluded_self_pair;
    summary.counted += p.summary.counted;
  }
  return std::move(part[0].counts);
}

// The reader's threads, at most one a rows_per_counting_thread.
size_t counting_threads(const GraphBuildOptions& opt, size_t rows) {
  return std::clamp<size_t>(rows / std::max<size_t>(opt.rows_per_counting_thread, 1), 1, vg_threads(opt.threads));
}

SourceCounts count_vg(ByteSource& source, const GraphBuildOptions& opt, Vocabulary& vocab, GraphBuildSummary& summary,
                      SourceSummary& src) {
  RelationshipTable table;
  VgReadOptions ro;
  ro.strict = opt.strict;
  ro.progress = opt.progress;
  ro.threads = opt.threads;
  ro.parser = opt.json_parser;
  ro.read_synsets = opt.category_key == GraphBuildOptions::CategoryKey::kSynset;
  auto t0 = Clock::now();
  read_vg_relationships(source, ro, table);
  src.images = table.images;
  src.relationships = table.relationships;
  summary.images += table.images;
  summary.relationships += table.relationships;
  summary.skipped.merge(table.skipped);

  // Normalise each distinct string once; rows then only look ids up.
  const std::vector<uint32_t> name_cat = vocab.categories(table.names, vg_threads(opt.threads));
  const std::vector<uint32_t> pred_id = vocab.predicates(table.predicates, vg_threads(opt.threads));
  SourceCounts counts;
  if (opt.category_key == GraphBuildOptions::CategoryKey::kSynset) {
    // Synset keys intern categories as they go (the vocabulary changes): one thread.
    Counter counter(summary, table.rows.size());
    for (const RawRelationship& r : table.rows) {
      uint32_t s = name_cat[r.subject], o = name_cat[r.object];
      if (r.subject_synset != RawRelationship::kNoSynset)
        s = vocab.synset_category(table.synsets.str(r.subject_synset), table.names.str(r.subject), 1);
      if (r.object_synset != RawRelationship::kNoSynset)
        o = vocab.synset_category(table.synsets.str(r.object_synset), table.names.str(r.object), 1);
      counter.add(s, o, pred_id[r.predicate], 1);
    }
    counts = counter.finish();
  } else {
    counts = count_rows_in_pieces(table.rows, name_cat, pred_id, counting_threads(opt, table.rows.size()), summary);
  }
  src.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return counts;
}

SourceCounts count_table(const CountTable& t, Vocabulary& vocab, GraphBuildSummary& summary, SourceSummary& src) {
  auto t0 = Clock::now();
  src.rows = t.rows.size();
  src.relationships = t.total_count;
  summary.relationships += t.total_count;
  std::vector<uint64_t> name_weight(t.names.size(), 0), pred_weight(t.predicates.size(), 0);
  for (const CountRow& r : t.rows) {
    name_weight[r.subject] += r.count;
    name_weight[r.object] += r.count;
    if (t.has_predicate) pred_weight[r.predicate] += r.count;
  }
  std::vector<uint32_t> name_cat(t.names.size()), pred_id(t.predicates.size());
  for (uint32_t i = 0; i < t.names.size(); ++i) name_cat[i] = vocab.category(t.names.str(i), name_weight[i]);
  for (uint32_t i = 0; i < t.predicates.size(); ++i) pred_id[i] = vocab.predicate(t.predicates.str(i), pred_weight[i]);
  const uint32_t any = t.has_predicate ? 0 : vocab.any_predicate();
  Counter counter(summary, t.rows.size());
  for (const CountRow& r : t.rows)
    counter.add(name_cat[r.subject], name_cat[r.object], t.has_predicate ? pred_id[r.predicate] : any, r.count);
  src.seconds = std::chrono::duration<double>(Clock::now() - t0).count();
  return counter.finish();
}

// Renames every category to the earliest spelling of the same thing (category_merge.h), in each
// source: pairs that become one pair sum, and a pair that becomes a self pair is excluded.
// Returns, per category id, the id it merged into.
std::vector<uint32_t> apply_same_thing_merges(Vocabulary& vocab, const names::NameNormalizer& names,
                                              const std::string& synsets_file, std::vector<SourceCounts>& sources,
                                              GraphBuildSummary& summary) {
  std::vector<std::string> categories(vocab.num_categories());
  for (uint32_t c = 0; c < categories.size(); ++c) categories[c] = std::string(vocab.category_name(c));
  std::unordered_map<std::string, std::string> senses;
  if (!synsets_file.empty()) senses = read_object_synsets(synsets_file);
  const std::vector<uint32_t> into = same_thing_merges(categories, names, senses.empty() ? nullptr : &senses);
  for (uint32_t c = 0; c < into.size(); ++c)
    if (into[c] != c) vocab.merge_raw_names(c, into[c]), ++summary.merged_categories;
  for (SourceCounts& sc : sources) {
    std::vector<uint64_t> frequency(sc.frequency.size(), 0);
    for (size_t c = 0; c < sc.frequency.size(); ++c) frequency[into[c]] += sc.frequency[c];
    sc.frequency.swap(frequency);
    size_t out = 0;
    for (const KeyCount& kc : sc.keys) {
      const uint32_t a = into[key_a(kc.key)], b = into[key_b(kc.key)];
      if (a == b) {
        summary.excluded_self_pair += kc.count;
        summary.counted -= kc.count;
        continue;
      }
      sc.keys[out++] = rekeyed(a, b, key_p(kc.key), kc);
    }
    sc.keys.resize(out);
    sort_and_sum(sc.keys);
  }
  return into;
}

// The category ids of the names in `files` (GraphBuildOptions::extra_category_files), interned
// with no occurrence; names that clean to nothing or fall outside --vocab are left out. A .csv
// file gives its first column below the header, but for the rows whose onlyAfterInteraction
// column (AI2-THOR's object_types.csv) says True: a sliced tomato is a state of a tomato.
std::set<uint32_t> extra_categories(const std::vector<std::string>& files, Vocabulary& vocab) {
  std::set<uint32_t> ids;
  for (const std::string& path : files) {
    const bool csv = std::filesystem::path(path).extension() == ".csv";
    size_t after_interaction = SIZE_MAX;  // the column, when the header names it
    for_each_line(read_whole_file(path), [&](std::string_view line, size_t number) {
      if (line.empty() || line[0] == '#') return;
      if (csv && number == 1) {
        const auto header = split(line, ',');
        after_interaction =
            static_cast<size_t>(std::find(header.begin(), header.end(), "onlyAfterInteraction") - header.begin());
        return;
      }
      if (csv) {
        const auto fields = split(line, ',');
        if (after_interaction < fields.size() && fields[after_interaction] == "True") return;
        line = fields[0];
      }
      if (line.find_first_of("\t,") != std::string_view::npos)
        throw Error(path + ":" + std::to_string(number) + ": expected one name per line, got '" + std::string(line) +
                    "'");
      if (const uint32_t id = vocab.category(line, 0); id < kOutOfVocabulary) ids.insert(id);
    });
  }
  return ids;
}

// "name (n); name (n)" in the list's order (Vocabulary::raw_names: most frequent first).
std::string format_raw(const std::vector<RawCount>& raw) {
  std::string out;
  for (const auto& [name, n] : raw) {
    if (!out.empty()) out += "; ";
    for (char c : name) out.push_back(c == '\t' || c == '\n' || c == '\r' ? ' ' : c);
    out += " (" + std::to_string(n) + ")";
  }
  return out;
}

std::string basename_of(const std::string& p) { return std::filesystem::path(p).filename().string(); }

// Which embedded sources are read: those asked for, or both when no input is given at all.
struct EmbeddedInputs {
  bool sample = false, vg150 = false;
};

EmbeddedInputs embedded_inputs(const GraphBuildOptions& opt) {
  const bool no_input =
      opt.vg_files.empty() && opt.count_files.empty() && !opt.use_embedded_sample && !opt.use_embedded_vg150;
  return {opt.use_embedded_sample || no_input, opt.use_embedded_vg150 || no_input};
}

// Aliases: user mappings first (earlier lines win), then the general lists, then the embedded
// sources' own list.
names::AliasTable load_object_aliases(const GraphBuildOptions& opt, const EmbeddedInputs& embedded) {
  names::AliasTable aliases;
  const bool camel = opt.names.split_camel_case;
  for (const auto& f : opt.mapping_files) aliases.load(f, camel);
  for (const auto& f : opt.object_alias_files) aliases.load(f, camel);
  if (embedded.sample || embedded.vg150)
    aliases.load_text(embedded_sample_aliases(), "embedded:household_aliases.txt", camel);
  return aliases;
}

names::AliasTable load_predicate_aliases(const GraphBuildOptions& opt) {
  names::AliasTable aliases;
  for (const auto& f : opt.predicate_alias_files) aliases.load(f, false);
  return aliases;
}

// The normalisers and the global dictionaries that every source is counted through. The members
// point at one another, so it is built in place and never copied or moved.
struct Normalisation {
  Normalisation(const GraphBuildOptions& opt, const EmbeddedInputs& embedded)
      : object_aliases(load_object_aliases(opt, embedded)),
        predicate_aliases(load_predicate_aliases(opt)),
        name_normalizer(&object_aliases, opt.names),
        predicate_normalizer(&predicate_aliases),
        selection(PredicateSelection::parse(opt.predicates, predicate_normalizer)),
        vocabulary_set(opt.vocabulary_file.empty() ? std::set<std::string>()
                                                   : read_vocabulary(opt.vocabulary_file, name_normalizer)),
        vocab(name_normalizer, predicate_normalizer, selection,
              opt.vocabulary_file.empty() ? nullptr : &vocabulary_set) {}
  Normalisation(const Normalisation&) = delete;
  Normalisation& operator=(const Normalisation&) = delete;

  names::AliasTable object_aliases, predicate_aliases;
  names::NameNormalizer name_normalizer;
  PredicateNormalizer predicate_normalizer;
  PredicateSelection selection;
  std::set<std::string> vocabulary_set;  // --vocab, empty without it
  Vocabulary vocab;
};

// Reads every source in order (embedded sample, --vg files, embedded VG150, --counts files) and
// counts each on its own; the summary gets the per-source lines and the reading totals.
std::vector<SourceCounts> count_every_source(const GraphBuildOptions& opt, const EmbeddedInputs& embedded,
                                             Vocabulary& vocab, GraphBuildSummary& summary) {
  std::vector<SourceCounts> per_source;
  auto t_read = Clock::now();
  if (embedded.sample) {
    SourceSummary src{"embedded:household_relationships.json", "embedded", embedded_sample_json().size()};
    auto bytes = embedded_sample_json();
    auto source = memory_byte_source(bytes.data(), bytes.size(), src.path);
    per_source.push_back(count_vg(*source, opt, vocab, summary, src));
    summary.sources.push_back(src);
  }
  for (const auto& f : opt.vg_files) {
    auto source = open_byte_source(f);
    SourceSummary src{f, "vg", source->progress_total()};
    per_source.push_back(count_vg(*source, opt, vocab, summary, src));
    summary.sources.push_back(src);
  }
  if (embedded.vg150) {
    SourceSummary src{"embedded:vg150_spatial_counts.tsv", "embedded", embedded_vg150_spatial_counts().size()};
    per_source.push_back(
        count_table(parse_count_table(embedded_vg150_spatial_counts(), src.path), vocab, summary, src));
    summary.sources.push_back(src);
  }
  for (const auto& f : opt.count_files) {
    SourceSummary src{f, "counts", std::filesystem::file_size(f)};
    per_source.push_back(count_table(read_count_table(f), vocab, summary, src));
    summary.sources.push_back(src);
  }
  summary.read_seconds = std::chrono::duration<double>(Clock::now() - t_read).count();
  for (const auto& s : summary.sources) summary.input_bytes += s.bytes;
  summary.raw_names = vocab.distinct_raw_names();
  summary.raw_predicates = vocab.distinct_raw_predicates();
  return per_source;
}

// Every source's counts in one: per category, and per (pair, predicate) key, sorted by key.
struct MergedCounts {
  std::vector<KeyCount> keys;
  std::vector<uint64_t> frequency;  // indexed by global category id
};

// Equal keys of several sources (sorted together) become one: their sum, or under --merge max
// the larger count with that source's direction.
void combine_equal_keys(std::vector<KeyCount>& keys, bool take_max) {
  radix_sort(keys);
  size_t out = 0;
  for (size_t i = 0; i < keys.size(); ++i) {
    if (out > 0 && keys[out - 1].key == keys[i].key) {
      KeyCount& last = keys[out - 1];
      if (!take_max)
        last.count += keys[i].count, last.forward += keys[i].forward;
      else if (keys[i].count > last.count)
        last = keys[i];  // the larger source's direction too
    } else {
      keys[out++] = keys[i];
    }
  }
  keys.resize(out);
}

// Merges the sources per key and per category (one source is taken as it is, without a copy).
MergedCounts merge_sources(std::vector<SourceCounts>& per_source, uint32_t num_categories, bool take_max) {
  MergedCounts m;
  m.frequency.assign(num_categories, 0);
  for (auto& sc : per_source) {
    for (size_t c = 0; c < sc.frequency.size(); ++c)
      m.frequency[c] = take_max ? std::max(m.frequency[c], sc.frequency[c]) : m.frequency[c] + sc.frequency[c];
    if (per_source.size() == 1) {
      m.keys = std::move(sc.keys);
      break;
    }
    m.keys.insert(m.keys.end(), sc.keys.begin(), sc.keys.end());
  }
  if (per_source.size() > 1) combine_equal_keys(m.keys, take_max);
  return m;
}

// The graph's numbering: kept categories and counted predicates, each sorted by name.
struct GraphNumbering {
  std::vector<uint32_t> kept;        // new category id -> global id
  std::vector<uint32_t> cat_new;     // global id -> new id, kEmpty when dropped as rare
  std::vector<uint32_t> pred_order;  // new predicate id -> global id
  std::vector<uint32_t> pred_new;    // global id -> new id
};

// The vocabulary: categories named at least min_category_count times, sorted by name; and the
// predicates that were counted, sorted by name.
// Categories in `extra` stay whatever their count.
GraphNumbering number_by_name(const Vocabulary& vocab, const std::vector<uint64_t>& freq, uint64_t min_category_count,
                              const std::set<uint32_t>& extra) {
  GraphNumbering n;
  for (uint32_t c = 0; c < vocab.num_categories(); ++c)
    if ((freq[c] > 0 && freq[c] >= min_category_count) || extra.count(c) > 0) n.kept.push_back(c);
  sort_by_name(n.kept, [&](uint32_t c) { return vocab.category_name(c); });
  n.cat_new.assign(vocab.num_categories(), kEmpty);
  for (uint32_t i = 0; i < n.kept.size(); ++i) n.cat_new[n.kept[i]] = i;
  if (n.kept.empty())
    throw Error("no categories left to build a graph from (all relationships were skipped or excluded)");

  n.pred_order.resize(vocab.num_predicates());
  for (uint32_t p = 0; p < n.pred_order.size(); ++p) n.pred_order[p] = p;
  sort_by_name(n.pred_order, [&](uint32_t p) { return vocab.predicate_name(p); });
  n.pred_new.resize(vocab.num_predicates());
  for (uint32_t i = 0; i < n.pred_order.size(); ++i) n.pred_new[n.pred_order[i]] = i;
  return n;
}

// Re-keys in the new numbering, dropping rare categories, and sorts again.
void renumber_keys(std::vector<KeyCount>& keys, const GraphNumbering& n, GraphBuildSummary& summary, size_t threads) {
  size_t out = 0;
  for (const KeyCount& kc : keys) {
    const uint32_t a = n.cat_new[key_a(kc.key)], b = n.cat_new[key_b(kc.key)];
    if (a == kEmpty || b == kEmpty) {
      summary.excluded_rare += kc.count;
      continue;
    }
    keys[out++] = rekeyed(a, b, n.pred_new[key_p(kc.key)], kc);
  }
  keys.resize(out);
  radix_sort(keys, threads);
}

void add_nodes(CooccurrenceGraph& g, const Vocabulary& vocab, const GraphNumbering& n,
               const std::vector<uint64_t>& freq) {
  for (uint32_t c : n.kept) {
    g.categories.emplace_back(vocab.category_name(c));
    g.category_frequency.push_back(freq[c]);
  }
  for (uint32_t p : n.pred_order) {
    g.predicates.emplace_back(vocab.predicate_name(p));
    g.predicate_spatial.push_back(vocab.spatial(p) ? 1 : 0);
  }
}

// Edges: groups the sorted keys by pair and applies the rule.
void add_edges(CooccurrenceGraph& g, const std::vector<KeyCount>& keys, const GraphBuildOptions& opt) {
  const bool rule_any = opt.edge_rule == GraphBuildOptions::EdgeRule::kAny;
  g.edge_count_begin.push_back(0);
  for (size_t i = 0; i < keys.size();) {
    size_t j = i;
    uint64_t total = 0, best = 0;
    while (j < keys.size() && (keys[j].key >> 16) == (keys[i].key >> 16)) {
      total += keys[j].count;
      best = std::max(best, keys[j].count);
      ++j;
    }
    if ((rule_any ? best : total) >= opt.min_count) {
      g.edges.push_back({key_a(keys[i].key), key_b(keys[i].key)});
      for (size_t k = i; k < j; ++k) {
        g.edge_count_predicate.push_back(key_p(keys[k].key));
        g.edge_count_value.push_back(keys[k].count);
        g.edge_count_forward.push_back(keys[k].forward);
      }
      g.edge_count_begin.push_back(g.edge_count_predicate.size());
    }
    i = j;
  }
}

// The build settings stored in the graph file (gnnav graph inspect prints them).
std::string graph_metadata_json(const GraphBuildOptions& opt, const GraphBuildSummary& summary,
                                const PredicateSelection& selection) {
  JsonWriter m(0);
  m.begin_object();
  m.field("format", "gnnav-graph").field("version", static_cast<uint64_t>(1));
  m.key("sources").begin_array();
  for (const auto& s : summary.sources)
    m.begin_object().field("kind", s.kind).field("name", basename_of(s.path)).field("bytes", s.bytes).end_object();
  m.end_array();
  m.field("category_key", opt.category_key == GraphBuildOptions::CategoryKey::kSynset ? "synset" : "name");
  m.field("split_camel_case", opt.names.split_camel_case).field("singularize", opt.names.singularize);
  m.field("join_compounds", opt.names.join_compounds).field("min_category_count", opt.min_category_count);
  m.field("predicates", selection.describe())
      .field("edge_rule", opt.edge_rule == GraphBuildOptions::EdgeRule::kAny ? "any" : "total");
  m.field("min_count", opt.min_count).field("merge", opt.merge == GraphBuildOptions::MergePolicy::kMax ? "max" : "sum");
  m.field("object_alias_files", static_cast<uint64_t>(opt.object_alias_files.size()));
  m.field("predicate_alias_files", static_cast<uint64_t>(opt.predicate_alias_files.size()));
  m.field("mapping_files", static_cast<uint64_t>(opt.mapping_files.size()));
  m.field("vocabulary", !opt.vocabulary_file.empty());
  if (opt.merge_same_things) m.field("merge_same_things", true);
  m.end_object();
  return m.str();
}

// categories.tsv: which raw names merged into each category (and the count of those that did).
std::string categories_report(const CooccurrenceGraph& g, const Vocabulary& vocab, const GraphNumbering& n,
                              GraphBuildSummary& summary) {
  std::string cats = "category\tfrequency\tdegree\traw_names\n";
  std::vector<RawCount> raw;
  for (uint32_t i = 0; i < n.kept.size(); ++i) {
    vocab.raw_names(n.kept[i], raw);
    if (raw.size() > 1 || (raw.size() == 1 && raw[0].raw != g.categories[i])) summary.merged_names += raw.size();
    cats += g.categories[i] + "\t" + std::to_string(g.category_frequency[i]) + "\t" + std::to_string(g.degree(i)) +
            "\t" + format_raw(raw) + "\n";
  }
  return cats;
}

// predicates.tsv: each counted predicate's total over the kept pairs and its raw forms.
std::string predicates_report(const CooccurrenceGraph& g, const Vocabulary& vocab, const GraphNumbering& n,
                              const std::vector<KeyCount>& keys) {
  std::string pr = "predicate\tspatial\tcount\traw_forms\n";
  std::vector<uint64_t> pred_total(g.predicates.size(), 0);
  for (const KeyCount& kc : keys) pred_total[key_p(kc.key)] += kc.count;
  std::vector<RawCount> raw;
  for (uint32_t i = 0; i < n.pred_order.size(); ++i) {
    vocab.raw_predicates(n.pred_order[i], raw);
    pr += g.predicates[i] + "\t" + (g.predicate_spatial[i] ? "1" : "0") + "\t" + std::to_string(pred_total[i]) + "\t" +
          format_raw(raw) + "\n";
  }
  return pr;
}

}  // namespace

GraphBuildResult build_cooccurrence_graph(const GraphBuildOptions& opt) {
  const auto t_start = Clock::now();
  GraphBuildResult result;
  GraphBuildSummary& summary = result.summary;
  const EmbeddedInputs embedded = embedded_inputs(opt);
  Normalisation norm(opt, embedded);
  Vocabulary& vocab = norm.vocab;
  if (opt.min_count == 0) throw Error("--min-count must be at least 1");

  std::vector<SourceCounts> per_source = count_every_source(opt, embedded, vocab, summary);
  // After the sources, so a spelling the relationships use stays the name when both merge.
  std::set<uint32_t> extra = extra_categories(opt.extra_category_files, vocab);
  if (opt.merge_same_things) {
    const std::vector<uint32_t> into =
        apply_same_thing_merges(vocab, norm.name_normalizer, opt.synsets_file, per_source, summary);
    std::set<uint32_t> merged_extra;
    for (uint32_t c : extra) merged_extra.insert(into[c]);
    extra.swap(merged_extra);
  }
  MergedCounts merged =
      merge_sources(per_source, vocab.num_categories(), opt.merge == GraphBuildOptions::MergePolicy::kMax);
  const GraphNumbering numbering = number_by_name(vocab, merged.frequency, opt.min_category_count, extra);
  renumber_keys(merged.keys, numbering, summary, vg_threads(opt.threads));

  CooccurrenceGraph& g = result.graph;
  add_nodes(g, vocab, numbering, merged.frequency);
  add_edges(g, merged.keys, opt);
  g.build_adjacency();
  g.split = make_link_split(g, opt.split_train, opt.split_val, opt.split_test, opt.seed);
  g.metadata_json = graph_metadata_json(opt, summary, norm.selection);

  // Reports of what merged where, side by side (each formats tens of thousands of lines).
  vocab.index_raw_forms();
  std::future<std::string> predicates_tsv =
      std::async(std::launch::async, [&] { return predicates_report(g, vocab, numbering, merged.keys); });
  result.categories_tsv = categories_report(g, vocab, numbering, summary);
  result.predicates_tsv = predicates_tsv.get();
  summary.total_seconds = std::chrono::duration<double>(Clock::now() - t_start).count();
  return result;
}

}  // namespace gnnav::dataset
