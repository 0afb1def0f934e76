#pragma once
// Threshold draws from several xoshiro256** streams at once, for dropout masks drawn in pieces
// of one serial stream (train/tape.h, draw_mask): out[s][i] = (draw i of streams[s] >> 40) >=
// threshold, each stream advanced by `count` draws. With AVX2 the streams' states sit in the
// lanes of 256-bit registers, four streams a register and two registers interleaved, so a step
// of eight streams costs about what one scalar step did (the generator is shifts, adds, xors
// and rotations, which AVX2 has on 64-bit lanes; the multiplications by 5 and 9 are a shift and
// an add). The values are the scalar generator's exactly: the same streams, the same masks.
#include <array>
#include <cstddef>
#include <cstdint>

#include "gnnav/common/random.h"

namespace gnnav {

inline constexpr size_t kRngLanes = 8;

void draw_threshold_lanes(std::array<Rng, kRngLanes>& streams, const std::array<uint8_t*, kRngLanes>& out, size_t count,
                          uint64_t threshold);

}  // namespace gnnav
