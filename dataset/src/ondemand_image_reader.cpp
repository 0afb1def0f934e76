#include "gnnav/dataset/ondemand_image_reader.h"

#include <simdjson.h>

#include <cstring>
#include <utility>

#include "ondemand_scalars.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

// On-Demand is compiled here, for this file's instruction set (dataset/CMakeLists.txt): with AVX2
// but without PCLMULQDQ simdjson would fall back to its scalar kernels, several times slower.
#if defined(__AVX2__) && !SIMDJSON_CAN_ALWAYS_RUN_HASWELL
#error "simdjson's On-Demand would run its scalar fallback: compile gnnav_dataset with -mpclmul"
#endif

namespace gnnav::dataset {

namespace od = simdjson::ondemand;

bool is_plain_json_number(std::string_view t) {
  // raw_json_token() keeps the whitespace after a scalar; JSON allows nothing else there.
  while (!t.empty() && (t.back() == ' ' || t.back() == '\n' || t.back() == '\r' || t.back() == '\t'))
    t.remove_suffix(1);
  size_t i = 0;
  const auto digit = [&](size_t k) { return k < t.size() && t[k] >= '0' && t[k] <= '9'; };
  if (i < t.size() && t[i] == '-') ++i;
  if (!digit(i)) return false;
  const size_t int_begin = i;
  if (t[i] == '0') {
    ++i;
  } else {
    while (digit(i)) ++i;
  }
  if (i - int_begin > 18) return false;
  if (i < t.size() && t[i] == '.') {
    ++i;
    if (!digit(i)) return false;
    while (digit(i)) ++i;
  }
  return i == t.size();  // an exponent, a second '0' or any other byte: the DOM reader decides
}

bool is_plain_json_number_padded(std::string_view t) {
#if defined(__SSE2__)
  if (t.empty() || t.size() > 16) return is_plain_json_number(t);
  // One 16-byte load and compare mark the digits; the runs of digits are then counted by
  // trailing zeros, where the loops above mispredicted at the end of every number.
  const __m128i v = _mm_loadu_si128(reinterpret_cast<const __m128i*>(t.data()));
  const __m128i d = _mm_sub_epi8(v, _mm_set1_epi8('0'));
  const __m128i is_digit = _mm_cmpeq_epi8(_mm_min_epu8(d, _mm_set1_epi8(9)), d);
  const uint32_t digits = static_cast<uint32_t>(_mm_movemask_epi8(is_digit)) & ((1u << t.size()) - 1);
  const auto run = [digits](size_t from) { return static_cast<size_t>(__builtin_ctz(~(digits >> from))); };
  size_t i = t[0] == '-' ? 1 : 0;
  const size_t n = run(i);
  if (n == 0 || n > 18 || (n > 1 && t[i] == '0')) return false;
  i += n;
  if (i < t.size() && t[i] == '.') {
    const size_t f = run(i + 1);
    if (f == 0) return false;
    i += 1 + f;
  }
  for (; i < t.size(); ++i)  // raw_json_token() keeps the whitespace after a scalar
    if (t[i] != ' ' && t[i] != '\n' && t[i] != '\r' && t[i] != '\t') return false;
  return true;
#else
  return is_plain_json_number(t);
#endif
}

struct OnDemandImageReader::Impl {
  od::parser parser;
  od::document doc;
};

namespace {

// key == lit with the literal's length fixed at compile time, so the compare is inlined: through
// string_view's operator== it was a call to memcmp for each of the ~20 keys of a relationship.
template <size_t N>
bool is_key(std::string_view key, const char (&lit)[N]) {
  return key.size() == N - 1 && std::memcmp(key.data(), lit, N - 1) == 0;
}

// The key of `f` as written, or false when it holds an escape (then the DOM reader decides).
bool plain_key(od::field& f, std::string_view& key) {
  const char* r = f.key().raw();
  size_t n = 0;
  while (r[n] != '"') {
    if (r[n] == '\\') return false;
    ++n;
  }
  key = std::string_view(r, n);
  return true;
}

// Nesting deeper than this goes to the DOM reader (a Visual Genome image is four levels deep):
// the checks below recurse, and a hostile file must not exhaust the stack.
constexpr int kMaxDepth = 64;

bool check_value(od::value v, int depth);

// fn(key, value) for every field of `o`, in order; false at the first field it refuses, or one
// with an escaped key.
template <class Fn>
bool for_each_field(od::object o, Fn&& fn) {
  for (auto r : o) {
    od::field f;
    std::string_view key;
    if (std::move(r).get(f) || !plain_key(f, key) || !fn(key, f.value())) return false;
  }
  return true;
}

bool check_object(od::object o, int depth) {
  return for_each_field(o, [depth](std::string_view, od::value v) { return check_value(v, depth); });
}

bool check_array(od::array a, int depth) {
  for (auto r : a) {
    od::value v;
    if (std::move(r).get(v) || !check_value(v, depth)) return false;
  }
  return true;
}

// True when `v` is valid JSON, checked without building it: what the DOM parser would accept.
bool check_value(od::value v, int depth) {
  od::json_type t;
  if (v.type().get(t)) return false;
  if ((t == od::json_type::object || t == od::json_type::array) && ++depth > kMaxDepth) return false;
  switch (t) {
    case od::json_type::object: {
      od::object o;
      return !v.get_object().get(o) && check_object(o, depth);
    }
    case od::json_type::array: {
      od::array a;
      return !v.get_array().get(a) && check_array(a, depth);
    }
    case od::json_type::number: return is_plain_json_number_padded(v.raw_json_token());
    default: return valid_string_or_literal(v, t);
  }
}

// An array of strings, calling `each` on every one; false when anything else is in it.
template <class Fn>
bool read_strings(od::value v, Fn&& each) {
  od::array a;
  if (v.get_array().get(a)) return false;
  for (auto r : a) {
    std::string_view s;
    if (std::move(r).get_string().get(s)) return false;
    each(s);
  }
  return true;
}

// {"name": ..., "names": [...], "synsets": [...], ...}: the first name wins, as in the DOM
// reader, and the first non-empty synset.
bool read_entity(od::value v, std::string_view& name, std::string_view& synset) {
  od::object o;
  if (v.get_object().get(o)) return false;
  bool has_name = false;
  const auto take_name = [&](std::string_view s) {
    if (!has_name) name = s;
    has_name = true;
  };
  const bool ok = for_each_field(o, [&](std::string_view key, od::value value) {
    if (is_key(key, "name")) {
      std::string_view s;
      if (value.get_string().get(s)) return false;
      take_name(s);
      return true;
    }
    if (is_key(key, "names")) return read_strings(value, take_name);
    if (is_key(key, "synsets"))
      return read_strings(value, [&](std::string_view s) {
        if (synset.empty()) synset = s;
      });
    return check_value(value, 2);
  });
  return ok && has_name;
}

bool read_relationship(od::value v, ImageRecords::Row& row) {
  od::object o;
  if (v.get_object().get(o)) return false;
  bool has_subject = false, has_object = false, has_predicate = false;
  // Each counted key once: a repeated one is the DOM reader's to resolve.
  const auto once = [](bool& seen) { return !std::exchange(seen, true); };
  const bool ok = for_each_field(o, [&](std::string_view key, od::value value) {
    if (is_key(key, "predicate")) return once(has_predicate) && !value.get_string().get(row.predicate);
    if (is_key(key, "subject")) return once(has_subject) && read_entity(value, row.subject, row.subject_synset);
    if (is_key(key, "object")) {
      row.object_synset_first = !has_subject;
      return once(has_object) && read_entity(value, row.object, row.object_synset);
    }
    return check_value(value, 1);
  });
  return ok && has_subject && has_object && has_predicate;
}

bool read_image(od::object image, ImageRecords& out) {
  bool has_relationships = false;
  const bool ok = for_each_field(image, [&](std::string_view key, od::value value) {
    if (!is_key(key, "relationships")) return check_value(value, 0);
    od::array rels;
    if (std::exchange(has_relationships, true) || value.get_array().get(rels)) return false;
    for (auto e : rels) {
      od::value rv;
      ImageRecords::Row& row = out.rows.emplace_back();
      if (std::move(e).get(rv) || !read_relationship(rv, row)) return false;
    }
    return true;
  });
  return ok && has_relationships;
}

}  // namespace

OnDemandImageReader::OnDemandImageReader() : impl_(std::make_unique<Impl>()) {}
OnDemandImageReader::~OnDemandImageReader() = default;

bool OnDemandImageReader::read(const char* p, size_t len, size_t capacity) {
  records_.rows.clear();
  od::object image;
  if (impl_->parser.iterate(p, len, capacity).get(impl_->doc) || impl_->doc.get_object().get(image)) return false;
  if (!read_image(image, records_)) return false;
  // Anything after the image's closing brace ("{...} {...}") is an error the DOM reader names.
  const char* rest = nullptr;
  return impl_->doc.current_location().get(rest) == simdjson::OUT_OF_BOUNDS;
}

}  // namespace gnnav::dataset
