#include "gnnav/common/rng_lanes.h"

#include <cstring>

#if defined(__AVX2__)
#include <immintrin.h>
#endif

namespace gnnav {

namespace {

void draw_threshold_scalar(std::array<Rng, kRngLanes>& streams, const std::array<uint8_t*, kRngLanes>& out,
                           size_t count, uint64_t threshold) {
  for (size_t i = 0; i < count; ++i)
    for (size_t s = 0; s < kRngLanes; ++s) out[s][i] = (streams[s].next() >> 40) >= threshold;
}

#if defined(__AVX2__)

// Four xoshiro256** states, word w of stream l in lane l of s[w].
struct Lanes {
  __m256i s[4];
};

Lanes load_lanes(const std::array<Rng, kRngLanes>& streams, size_t first) {
  alignas(32) uint64_t words[4][4];
  for (size_t l = 0; l < 4; ++l) {
    const auto st = streams[first + l].state();
    for (size_t w = 0; w < 4; ++w) words[w][l] = st[w];
  }
  Lanes v;
  for (size_t w = 0; w < 4; ++w) v.s[w] = _mm256_load_si256(reinterpret_cast<const __m256i*>(words[w]));
  return v;
}

void store_lanes(const Lanes& v, std::array<Rng, kRngLanes>& streams, size_t first) {
  alignas(32) uint64_t words[4][4];
  for (size_t w = 0; w < 4; ++w) _mm256_store_si256(reinterpret_cast<__m256i*>(words[w]), v.s[w]);
  for (size_t l = 0; l < 4; ++l)
    streams[first + l] = Rng::from_state({words[0][l], words[1][l], words[2][l], words[3][l]});
}

inline __m256i rotl(__m256i x, int k) { return _mm256_or_si256(_mm256_slli_epi64(x, k), _mm256_srli_epi64(x, 64 - k)); }

// One step of Rng::next() in every lane; returns the four outputs' bits 40..63 compared with
// the threshold (all ones where >=).
inline __m256i step(Lanes& v, __m256i threshold_minus_one) {
  const __m256i s1 = v.s[1];
  const __m256i times5 = _mm256_add_epi64(_mm256_slli_epi64(s1, 2), s1);
  const __m256i r = rotl(times5, 7);
  const __m256i result = _mm256_add_epi64(_mm256_slli_epi64(r, 3), r);  // * 9
  const __m256i t = _mm256_slli_epi64(s1, 17);
  v.s[2] = _mm256_xor_si256(v.s[2], v.s[0]);
  v.s[3] = _mm256_xor_si256(v.s[3], s1);
  v.s[1] = _mm256_xor_si256(s1, v.s[2]);
  v.s[0] = _mm256_xor_si256(v.s[0], v.s[3]);
  v.s[2] = _mm256_xor_si256(v.s[2], t);
  v.s[3] = rotl(v.s[3], 45);
  // result >> 40 < 2^24: the signed comparison is the unsigned one.
  return _mm256_cmpgt_epi64(_mm256_srli_epi64(result, 40), threshold_minus_one);
}

void draw_threshold_avx2(std::array<Rng, kRngLanes>& streams, const std::array<uint8_t*, kRngLanes>& out, size_t count,
                         uint64_t threshold) {
  if (threshold == 0 || threshold > (uint64_t{1} << 24)) {  // every draw passes, or none can
    draw_threshold_scalar(streams, out, count, threshold);
    return;
  }
  Lanes a = load_lanes(streams, 0), b = load_lanes(streams, 4);
  const __m256i limit = _mm256_set1_epi64x(static_cast<long long>(threshold - 1));
  const __m256i one = _mm256_set1_epi64x(1);
  size_t i = 0;
  // Eight draws a lane gathered into its 64-bit word, a byte each (the first in the lowest byte,
  // where a little-endian store puts out[l][i]), then stored eight bytes at a time.
  for (; i + 8 <= count; i += 8) {
    __m256i bytes_a = _mm256_setzero_si256(), bytes_b = _mm256_setzero_si256();
    for (int j = 0; j < 8; ++j) {
      const __m256i bit_a = _mm256_and_si256(step(a, limit), one), bit_b = _mm256_and_si256(step(b, limit), one);
      bytes_a = _mm256_or_si256(_mm256_srli_epi64(bytes_a, 8), _mm256_slli_epi64(bit_a, 56));
      bytes_b = _mm256_or_si256(_mm256_srli_epi64(bytes_b, 8), _mm256_slli_epi64(bit_b, 56));
    }
    alignas(32) uint64_t words[8];
    _mm256_store_si256(reinterpret_cast<__m256i*>(words), bytes_a);
    _mm256_store_si256(reinterpret_cast<__m256i*>(words + 4), bytes_b);
    for (size_t l = 0; l < kRngLanes; ++l) std::memcpy(out[l] + i, &words[l], 8);
  }
  for (; i < count; ++i) {
    const int low = _mm256_movemask_pd(_mm256_castsi256_pd(step(a, limit)));
    const int high = _mm256_movemask_pd(_mm256_castsi256_pd(step(b, limit)));
    for (size_t l = 0; l < 4; ++l) {
      out[l][i] = static_cast<uint8_t>((low >> l) & 1);
      out[4 + l][i] = static_cast<uint8_t>((high >> l) & 1);
    }
  }
  store_lanes(a, streams, 0);
  store_lanes(b, streams, 4);
}

#endif

}  // namespace

void draw_threshold_lanes(std::array<Rng, kRngLanes>& streams, const std::array<uint8_t*, kRngLanes>& out, size_t count,
                          uint64_t threshold) {
#if defined(__AVX2__)
  draw_threshold_avx2(streams, out, count, threshold);
#else
  draw_threshold_scalar(streams, out, count, threshold);
#endif
}

}  // namespace gnnav
