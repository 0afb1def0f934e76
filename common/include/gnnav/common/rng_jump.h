#pragma once
// Jumps an Rng ahead by n draws without drawing them, so that one stream can be drawn in
// parallel pieces and still be the stream: piece k starts where k * n / T draws would leave it.
//
// xoshiro256's state update (not its output scrambler) is linear over GF(2): the 256 state bits
// after a step are s' = M s for a fixed 256 x 256 bit matrix M, whose column j is one step from
// the state with only bit j set. n steps are M^n, made by repeated squaring (about 2 log2 n
// products of 256 x 256 bit matrices, a few milliseconds for millions of draws), once per n; a
// jump is then one matrix-vector product. Vigna's published jump() is M^(2^128); this is the
// same construction for any n.
#include <array>
#include <cstdint>

#include "gnnav/common/random.h"

namespace gnnav {

class RngJump {
 public:
  // M^n.
  explicit RngJump(uint64_t n);
  // `r` advanced by n draws: the same state as n calls of r.next().
  Rng apply(const Rng& r) const;

 private:
  using State = std::array<uint64_t, 4>;
  using Matrix = std::array<State, 256>;  // column j: the image of state bit j
  static State times(const Matrix& m, const State& v);
  static Matrix times(const Matrix& a, const Matrix& b);
  Matrix m_;
};

}  // namespace gnnav
