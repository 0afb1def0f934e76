#include "gnnav/dataset/json_array_splitter.h"

#include <bit>
#include <string>

#include "gnnav/common/error.h"

#if defined(__AVX2__) || defined(__PCLMUL__)
#include <immintrin.h>
#elif defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace gnnav::dataset {

namespace {

bool is_json_space(char c) { return c == ' ' || c == '\n' || c == '\r' || c == '\t'; }

std::string describe(char c) {
  unsigned char u = static_cast<unsigned char>(c);
  if (u >= 0x20 && u < 0x7f) return std::string("'") + c + "'";
  static const char* hex = "0123456789abcdef";
  return std::string("byte 0x") + hex[u >> 4] + hex[u & 15];
}

#if defined(__AVX2__) || defined(__SSE2__)
// 64 bytes in vector registers: two of AVX2's 32-byte registers, or four of SSE2's.
#if defined(__AVX2__)
struct Block {
  __m256i v[2];
  explicit Block(const char* p)
      : v{_mm256_loadu_si256(reinterpret_cast<const __m256i*>(p)),
          _mm256_loadu_si256(reinterpret_cast<const __m256i*>(p + 32))} {}
};

// Bit i of the result is set when byte i of the block equals `c` (after OR-ing `fold` into
// every byte, which lets one compare catch '{' and '[' together: they differ by 0x20).
inline uint64_t match(const Block& b, char c, char fold) {
  const __m256i t = _mm256_set1_epi8(c), f = _mm256_set1_epi8(fold);
  const auto half = [&](__m256i v) {
    return static_cast<uint64_t>(
        static_cast<uint32_t>(_mm256_movemask_epi8(_mm256_cmpeq_epi8(_mm256_or_si256(v, f), t))));
  };
  return half(b.v[0]) | half(b.v[1]) << 32;
}
#else
struct Block {
  __m128i v[4];
  explicit Block(const char* p) {
    for (int k = 0; k < 4; ++k) v[k] = _mm_loadu_si128(reinterpret_cast<const __m128i*>(p + 16 * k));
  }
};

inline uint64_t match(const Block& b, char c, char fold) {
  const __m128i t = _mm_set1_epi8(c), f = _mm_set1_epi8(fold);
  uint64_t m = 0;
  for (int k = 0; k < 4; ++k)
    m |= static_cast<uint64_t>(static_cast<uint32_t>(_mm_movemask_epi8(_mm_cmpeq_epi8(_mm_or_si128(b.v[k], f), t))))
         << (16 * k);
  return m;
}
#endif

// Population count: the POPCNT instruction where the build has it (x86-64-v2 and later), else
// without it (std::popcount would become a library call on the x86-64 baseline).
inline uint64_t count_bits(uint64_t x) {
#if defined(__POPCNT__)
  return static_cast<uint64_t>(std::popcount(x));
#else
  x = x - ((x >> 1) & 0x5555555555555555ull);
  x = (x & 0x3333333333333333ull) + ((x >> 2) & 0x3333333333333333ull);
  x = (x + (x >> 4)) & 0x0f0f0f0f0f0f0f0full;
  return (x * 0x0101010101010101ull) >> 56;
#endif
}

// Bit i = XOR of bits 0..i: 1 from an opening quote up to (not including) its closing quote.
// A carry-less multiply by all ones computes it in one instruction (the dataset library is
// built with PCLMULQDQ, dataset/CMakeLists.txt), else six shifts.
inline uint64_t prefix_xor(uint64_t x) {
#if defined(__PCLMUL__)
  return static_cast<uint64_t>(
      _mm_cvtsi128_si64(_mm_clmulepi64_si128(_mm_set_epi64x(0, static_cast<int64_t>(x)), _mm_set1_epi8(-1), 0)));
#else
  x ^= x << 1;
  x ^= x << 2;
  x ^= x << 4;
  x ^= x << 8;
  x ^= x << 16;
  x ^= x << 32;
  return x;
#endif
}
#endif

}  // namespace

void JsonArraySplitter::structural(char c, uint64_t pos, const ElementFn& on_element) {
  switch (c) {
    case '{':
    case '[': ++depth_; return;
    case '}':
    case ']':
      if (depth_ == 1) {
        if (c != ']')
          throw JsonStructureError("byte " + std::to_string(pos) +
                                   ": expected ',' or ']' in the top-level array (opened at byte " +
                                   std::to_string(open_offset_) + "), found '}'");
        on_element(elem_begin_, pos, true);
        ++elements_;
        depth_ = 0;
        phase_ = Phase::kAfter;
        elem_begin_ = pos + 1;
        return;
      }
      --depth_;
      return;
    case ',':
      if (depth_ == 1) {
        on_element(elem_begin_, pos, false);
        ++elements_;
        elem_begin_ = pos + 1;
      }
      return;
    default: return;
  }
}

void JsonArraySplitter::scalar(const char* data, size_t from, size_t to, uint64_t offset, const ElementFn& on_element) {
  for (size_t i = from; i < to; ++i) {
    const char c = data[i];
    if (phase_ != Phase::kInArray) {
      if (is_json_space(c)) continue;
      if (phase_ == Phase::kBefore && c == '[') {
        phase_ = Phase::kInArray;
        depth_ = 1;
        open_offset_ = offset + i;
        elem_begin_ = offset + i + 1;
        continue;
      }
      if (phase_ == Phase::kBefore)
        throw JsonStructureError("byte " + std::to_string(offset + i) +
                                 ": expected '[' (the top-level array of images), found " + describe(c) +
                                 "; is this a Visual Genome relationships.json?");
      throw JsonStructureError("byte " + std::to_string(offset + i) + ": unexpected " + describe(c) +
                               " after the end of the top-level array");
    }
    if (in_string_) {
      if (escaped_)
        escaped_ = false;
      else if (c == '\\')
        escaped_ = true;
      else if (c == '"')
        in_string_ = false;
      continue;
    }
    if (c == '"') {
      in_string_ = true;
      continue;
    }
    structural(c, offset + i, on_element);
  }
}

void JsonArraySplitter::scan(const char* data, size_t len, uint64_t offset, const ElementFn& on_element) {
  size_t i = 0;
#if defined(__AVX2__) || defined(__SSE2__)
  while (i + 64 <= len) {
    if (phase_ != Phase::kInArray || escaped_) {
      // Outside the array every byte matters; after a backslash the next byte is special.
      size_t stop = i + 64;
      scalar(data, i, stop, offset, on_element);
      i = stop;
      continue;
    }
    const Block v(data + i);
    const uint64_t backslash = match(v, '\\', 0);
    if (backslash != 0) {
      scalar(data, i, i + 64, offset, on_element);
      i += 64;
      continue;
    }
    const uint64_t quotes = match(v, '"', 0);
    const uint64_t inside = prefix_xor(quotes) ^ (in_string_ ? ~0ull : 0ull);
    in_string_ = (inside >> 63) != 0;
    const uint64_t outside = ~inside & ~quotes;
    const uint64_t opens = match(v, '{', 0x20) & outside;
    const uint64_t closes = match(v, '}', 0x20) & outside;
    const uint64_t commas = match(v, ',', 0) & outside;
    const uint64_t n_close = count_bits(closes);
    if (depth_ >= n_close + 2) {
      // Depth stays at 2 or more throughout the block: no top-level comma or close can be here.
      depth_ = depth_ + count_bits(opens) - n_close;
      i += 64;
      continue;
    }
    uint64_t events = opens | closes | commas;
    size_t resume = i + 64;
    while (events != 0) {
      const int bit = std::countr_zero(events);
      events &= events - 1;
      structural(data[i + static_cast<size_t>(bit)], offset + i + static_cast<size_t>(bit), on_element);
      if (phase_ == Phase::kAfter) {
        resume = i + static_cast<size_t>(bit) + 1;
        in_string_ = false;
        break;
      }
    }
    if (resume != i + 64) scalar(data, resume, i + 64, offset, on_element);
    i += 64;
  }
#endif
  scalar(data, i, len, offset, on_element);
}

void JsonArraySplitter::finish(uint64_t total_bytes) const {
  if (phase_ == Phase::kBefore)
    throw JsonStructureError("byte " + std::to_string(total_bytes) +
                             ": unexpected end of input, expected '[' (the top-level array of images)");
  if (phase_ == Phase::kInArray) {
    std::string where = in_string_ ? " inside a string" : "";
    throw JsonStructureError("byte " + std::to_string(total_bytes) + ": unexpected end of input" + where +
                             ": the top-level array opened at byte " + std::to_string(open_offset_) +
                             " is not closed (truncated file?); the unfinished element starts at byte " +
                             std::to_string(elem_begin_));
  }
}

}  // namespace gnnav::dataset
