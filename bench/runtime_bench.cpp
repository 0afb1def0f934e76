// Runtime latency (Google Benchmark): observe() followed by next_area() on a scene of 100
// objects with 50 stationary candidates, the default model shape (GloVe 100-d, 8x8 -> 64, MLP),
// one thread; model load time; heap allocations per query (counted by replacing operator new).
// Run: build/bench/gnnav_runtime_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>
#include <omp.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <new>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/random.h"
#include "gnnav/runtime/search_session.h"

namespace {
std::atomic<long> g_allocations{0};
}  // namespace

// GCC cannot see that these two match (malloc/free behind new/delete) and warns; they do.
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
void* operator new(std::size_t n) {
  ++g_allocations;
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }

namespace {

using namespace gnnav;

// A model of the default shape with random weights: the arithmetic is what a trained one does.
std::string model_bytes(int vocabulary) {
  models::ModelConfig c;  // GloVe 100-d, 8 heads x 8, -> 64, MLP 64
  models::ModelFile m(c);
  Rng rng(1);
  for (float& v : m.params.values) v = 0.2f * (rng.uniform_float() - 0.5f);
  for (int i = 0; i < vocabulary; ++i) m.vocabulary.push_back("category" + std::to_string(1000 + i));
  m.node_features = models::Matrix<float>::Random(vocabulary, 100);
  return models::serialize_model(m);
}

const runtime::RuntimeModel& model() {
  static const runtime::RuntimeModel m = runtime::RuntimeModel::from_bytes(model_bytes(150), "bench");
  return m;
}

runtime::SceneGraph scene_of(int objects, int stationary, Rng& rng) {
  runtime::SceneGraph s;
  for (int i = 0; i < objects; ++i) {
    runtime::SceneObject o;
    o.label = "o" + std::to_string(i);
    o.category = static_cast<int32_t>(rng.below(150));
    o.position = {static_cast<float>(rng.uniform_double() * 8), 0.8f, static_cast<float>(rng.uniform_double() * 8)};
    o.stationary = i < stationary;
    s.add(o);
  }
  return s;
}

void BM_ObserveThenNextArea(benchmark::State& state) {
  omp_set_num_threads(1);
  Rng rng(7);
  const runtime::SceneGraph scene = scene_of(99, 50, rng);
  std::vector<double> us;
  long allocs = 0, queries = 0;
  runtime::SearchSession session(model(), scene, 3, {1 << 30, 0});
  for (auto _ : state) {
    // Each query sees one more object (the 100th) and asks again; a fresh session every 40
    // queries keeps candidates available.
    if (session.visited().size() >= 40) {
      state.PauseTiming();
      session = runtime::SearchSession(model(), scene, 3, {1 << 30, 0});
      state.ResumeTiming();
    }
    const long a0 = g_allocations.load();
    const auto t0 = std::chrono::steady_clock::now();
    session.observe({runtime::Detection{"cup", 5, {1.f, 0.9f, 1.f}, false, -1}});
    auto area = session.next_area();
    benchmark::DoNotOptimize(area);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
    allocs += g_allocations.load() - a0;
    ++queries;
  }
  std::sort(us.begin(), us.end());
  state.counters["p50_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
  state.counters["allocs_per_query"] = static_cast<double>(allocs) / static_cast<double>(queries);
}
BENCHMARK(BM_ObserveThenNextArea)->Unit(benchmark::kMicrosecond)->Iterations(2000);

void BM_ModelLoad(benchmark::State& state) {
  const auto path = std::filesystem::temp_directory_path() / "gnnav_bench_model.safetensors";
  write_file_atomically(path, model_bytes(5000));  // a large vocabulary: 5,000 categories
  std::vector<double> ms;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto m = runtime::RuntimeModel::load(path);
    benchmark::DoNotOptimize(m);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  state.counters["p50_ms"] = ms[ms.size() / 2];
  state.counters["file_MB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e6;
  std::filesystem::remove(path);
}
BENCHMARK(BM_ModelLoad)->Unit(benchmark::kMillisecond)->Iterations(50);

}  // namespace

BENCHMARK_MAIN();
