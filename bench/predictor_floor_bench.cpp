// The floor under a GAT epoch on bench/train_speed.py's graph (Google Benchmark): the MLP link
// predictor's three matrix products alone, at the epoch's 510,000 pairs in the trainer's tiles
// of 1,024, on the trainer's threads and with its fixed GEMM blocking:
//   pre = z W1   [1024 x 64] x [64 x 64]     (forward)
//   dW1 += z^T d_pre   [64 x 1024] x [1024 x 64]
//   d_z = d_pre W1^T   [1024 x 64] x [64 x 64]
// These are fixed by the model (the paper's MLP on h_u (*) h_v, 64 -> 64), not by gnnav: an
// epoch cannot take less, and PyTorch's epoch time over this is the ceiling of the speed-up
// bench/train_speed.py can show. It reports the products' GFLOP/s, an epoch's products in
// seconds (counter epoch_s), and the same on one thread.
// Run: build/bench/gnnav_predictor_floor_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <omp.h>

#include <vector>

#include "gnnav/models/element_ranges.h"
#include "gnnav/models/ops.h"
#include "gnnav/models/tensor.h"
#include "gnnav/train/fixed_gemm_blocking.h"

namespace {

using gnnav::models::Matrix;

constexpr Eigen::Index kPairs = 510000, kF = 64, kK = 64;

struct TileState {
  Matrix<float> z, pre, d_pre, d_z, d_w1;
};

void ThreeProducts(benchmark::State& state) {
  const int threads = static_cast<int>(state.range(0));
  omp_set_num_threads(threads);
  const gnnav::train::FixedGemmBlocking blocking;
  const Matrix<float> w1 = Matrix<float>::Random(kF, kK);
  std::vector<TileState> tiles(static_cast<size_t>(threads));
  for (auto& t : tiles) {
    t.z = Matrix<float>::Random(gnnav::models::kPairTile, kF);
    t.d_pre = Matrix<float>::Random(gnnav::models::kPairTile, kK);
    t.d_w1 = Matrix<float>::Zero(kF, kK);
  }
  for (auto _ : state) {
    gnnav::models::for_row_tiles(kPairs, gnnav::models::kPairTile, tiles,
                                 [&](Eigen::Index, Eigen::Index n, TileState& t) {
                                   const auto z = t.z.topRows(n);
                                   const auto d_pre = t.d_pre.topRows(n);
                                   t.pre.noalias() = z * w1;
                                   t.d_w1.noalias() += z.transpose() * d_pre;
                                   t.d_z.noalias() = d_pre * w1.transpose();
                                 });
    benchmark::DoNotOptimize(tiles[0].d_w1.data());
    benchmark::ClobberMemory();
  }
  const double flops = 3.0 * 2.0 * kPairs * kF * kK;
  state.counters["GFLOP/s"] = benchmark::Counter(flops * 1e-9, benchmark::Counter::kIsIterationInvariantRate);
  state.counters["epoch_s"] =
      benchmark::Counter(1.0, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
}
BENCHMARK(ThreeProducts)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond)->UseRealTime()->MinTime(1.0);

}  // namespace

BENCHMARK_MAIN();
