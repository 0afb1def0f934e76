#pragma once
// o[h*F + c] += a[h] * x[h*F + c] for every head h and feature c < F: the inner step of the
// attention's aggregation, forward (into a destination, from each source) and backward (into a
// source, from each destination). One head's features are contiguous in both rows. Eigen maps,
// because they promise no aliasing (a plain loop gets a runtime alias check per head, and
// Eigen's dynamic segments cost more than the arithmetic at F = 8); F = 8, the first layer's
// shape, is a fixed-size map: one vector FMA per head. Elementwise, so each element's sum is
// that of any other loop taking the same terms in the same order.
#include <Eigen/Core>
#include <cstdint>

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
  else if (f == 64)  // the second layer's shape: whole packets, no alignment peel
    add_weighted_heads_of<64>(o, x, a, heads, f);
  else
    add_weighted_heads_of<Eigen::Dynamic>(o, x, a, heads, f);
}

// o[H*F] = sum over the edges k in [first, last) of add_weighted_heads' terms for source
// src[k] with weights alpha[k*H .. k*H + H): one destination's aggregation with its H*F sums
// kept in registers across the edges (kH * kF / packet size of them: 8 for the default layers'
// 8 x 8 and 1 x 64). Adding into a zeroed row in memory instead paid a store and a reload an
// edge, each waiting on the last. The same values: each sum starts at zero and takes the terms
// in edge order, each term the packet multiply and add Eigen's `o += a * x` does (the packet
// chosen as Eigen chooses it for a fixed-size segment of kF: lanes are independent, so its
// width changes no value, and a compiler that fuses the one fuses the other).
template <int kH, int kF, class T>
inline void sum_weighted_heads(T* o, const T* x, Eigen::Index cols, const int32_t* src, const T* alpha, int32_t first,
                               int32_t last) {
  namespace ei = Eigen::internal;
  using Packet = typename ei::find_best_packet<T, kF>::type;
  constexpr int kP = ei::unpacket_traits<Packet>::size, kPer = kF / kP;
  static_assert(kF % kP == 0, "a head's features are whole packets");
  Packet acc[kH * kPer];
  for (Packet& p : acc) p = ei::pset1<Packet>(T(0));
  for (int32_t k = first; k < last; ++k) {
    const T* xs = x + Eigen::Index{src[k]} * cols;
    const T* a = alpha + Eigen::Index{k} * kH;
    for (int h = 0; h < kH; ++h) {
      const Packet w = ei::pset1<Packet>(a[h]);
      for (int q = 0; q < kPer; ++q)
        acc[h * kPer + q] = ei::padd(acc[h * kPer + q], ei::pmul(w, ei::ploadu<Packet>(xs + h * kF + q * kP)));
    }
  }
  for (int j = 0; j < kH * kPer; ++j) ei::pstoreu(o + j * kP, acc[j]);
}

}  // namespace gnnav::models
