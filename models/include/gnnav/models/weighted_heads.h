#pragma once
// o[h*F + c] += a[h] * x[h*F + c] for every head h and feature c < F: the inner step of the
// attention's aggregation, forward (into a destination, from each source) and backward (into a
// source, from each destination). One head's features are contiguous in both rows. Eigen maps,
// because they promise no aliasing (a plain loop gets a runtime alias check per head, and
// Eigen's dynamic segments cost more than the arithmetic at F = 8); F = 8, the first layer's
// shape, is a fixed-size map: one vector FMA per head. Elementwise, so each element's sum is
// that of any other loop taking the same terms in the same order.
#include <Eigen/Core>

namespace gnnav::models {

template <int kF, class T>
inline void add_weighted_heads_of(T* o, const T* x, const T* a, Eigen::Index heads, Eigen::Index f) {
  using Out = Eigen::Map<Eigen::Array<T, kF, 1>>;
  using In = Eigen::Map<const Eigen::Array<T, kF, 1>>;
  for (Eigen::Index h = 0; h < heads; ++h) Out(o + h * f, f) += a[h] * In(x + h * f, f);
}

template <class T>
inline void add_weighted_heads(T* o, const T* x, const T* a, Eigen::Index heads, Eigen::Index f) {
  if (f == 8)
    add_weighted_heads_of<8>(o, x, a, heads, f);
  else
    add_weighted_heads_of<Eigen::Dynamic>(o, x, a, heads, f);
}

}  // namespace gnnav::models
