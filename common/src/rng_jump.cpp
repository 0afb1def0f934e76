#include "gnnav/common/rng_jump.h"

namespace gnnav {

RngJump::State RngJump::times(const Matrix& m, const State& v) {
  State out{0, 0, 0, 0};
  for (size_t j = 0; j < 256; ++j)
    if ((v[j / 64] >> (j % 64)) & 1u)
      for (size_t w = 0; w < 4; ++w) out[w] ^= m[j][w];
  return out;
}

// (a b) column j = a (b column j).
RngJump::Matrix RngJump::times(const Matrix& a, const Matrix& b) {
  Matrix out;
  for (size_t j = 0; j < 256; ++j) out[j] = times(a, b[j]);
  return out;
}

RngJump::RngJump(uint64_t n) {
  Matrix step;  // M: one step from each unit state
  for (size_t j = 0; j < 256; ++j) {
    State unit{0, 0, 0, 0};
    unit[j / 64] = uint64_t{1} << (j % 64);
    Rng r = Rng::from_state(unit);
    r.next();
    step[j] = r.state();
  }
  for (size_t j = 0; j < 256; ++j) {  // the identity
    m_[j] = State{0, 0, 0, 0};
    m_[j][j / 64] = uint64_t{1} << (j % 64);
  }
  for (; n != 0; n >>= 1) {  // powers of M commute, so the order of the products is free
    if (n & 1u) m_ = times(m_, step);
    if (n > 1) step = times(step, step);
  }
}

Rng RngJump::apply(const Rng& r) const { return Rng::from_state(times(m_, r.state())); }

}  // namespace gnnav
