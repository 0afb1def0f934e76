#pragma once
// Eigen chooses the depth of its matrix-product blocks from the CPU's cache sizes, read at run
// time, and a product whose depth is split into blocks sums in another order. So one build
// trained other weights on a CPU with another L1: with two threads the depth splits at 288 on a
// 32 KiB L1 and at 320 on a 48 KiB one. The backward products of training (dW = X^T dY, whose
// depth is the batch) are that deep; inference's are not. Training fixes the sizes for its
// scope, so a build trains the same weights on every machine of its instruction set: the values
// are those of the machine the defaults were chosen on (docs/reliability.md, "Training on
// another CPU"). The caller's sizes come back afterwards.
#include <Eigen/Core>
#include <cstddef>

namespace gnnav::train {

class FixedGemmBlocking {
 public:
  static constexpr std::ptrdiff_t kL1 = 48 * 1024, kL2 = 2 * 1024 * 1024, kL3 = 32 * 1024 * 1024;
  FixedGemmBlocking() : l1_(Eigen::l1CacheSize()), l2_(Eigen::l2CacheSize()), l3_(Eigen::l3CacheSize()) {
    Eigen::setCpuCacheSizes(kL1, kL2, kL3);
  }
  ~FixedGemmBlocking() { Eigen::setCpuCacheSizes(l1_, l2_, l3_); }
  FixedGemmBlocking(const FixedGemmBlocking&) = delete;
  FixedGemmBlocking& operator=(const FixedGemmBlocking&) = delete;

 private:
  std::ptrdiff_t l1_, l2_, l3_;
};

}  // namespace gnnav::train
