// Runtime latency (Google Benchmark): observe() followed by next_area() on a scene of 100
// objects with 50 stationary candidates, the default model shape (GloVe 100-d, 8x8 -> 64, MLP),
// one thread; model load time; heap allocations per query (counted by replacing operator new).
// Run: build/bench/gnnav_runtime_bench --benchmark_counters_tabular=true
#include <benchmark/benchmark.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <new>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/random.h"
#include "gnnav/runtime/goal_parser.h"
#include "gnnav/runtime/home_memory_file.h"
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

// A model of the trainer's default shape (GloVe 100-d and a learned 64-d embedding, 8 heads x 8
// -> 64, MLP 64) with random weights: the arithmetic is what a trained one does.
std::string model_bytes(int vocabulary) {
  models::ModelConfig c;
  c.features = models::ModelConfig::Features::kGloveAndLearned;
  c.num_nodes = vocabulary;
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
  Rng rng(7);
  // Sessions start from 95 known objects, 55 of them stationary, and run 10 queries each, so
  // the scenes queried hold 96-105 objects (mean 100.5) and 46-55 candidates (mean 50.5).
  const runtime::SceneGraph scene = scene_of(95, 55, rng);
  constexpr int kQueriesPerSession = 10;
  std::vector<double> us;
  us.reserve(1 << 16);
  // A query's passes run in contexts of their size class, each made on its first use (context_pool.h):
  // allocations are counted over all queries but the first, and over the second half alone.
  constexpr long kWarmQueries = 10000;
  long allocs = 0, warm_allocs = 0, queries = 0;
  std::vector<runtime::Detection> seen = {runtime::Detection{"cup", 5, {1.f, 0.9f, 1.f}, false, -1}};
  runtime::SearchSession session(model(), scene, 3, {1 << 30, 0});
  for (auto _ : state) {
    if (session.visited().size() >= kQueriesPerSession) {
      state.PauseTiming();
      session.restart(scene, 3);
      state.ResumeTiming();
    }
    // One new object somewhere in the 8 m x 8 m room per query.
    // (never the target, category 3: finding it would end the session and skip the prediction)
    const auto c = static_cast<int32_t>(rng.below(149));
    seen[0].category = c >= 3 ? c + 1 : c;
    seen[0].position = {static_cast<float>(rng.uniform_double() * 8), 0.9f,
                        static_cast<float>(rng.uniform_double() * 8)};
    const long a0 = g_allocations.load();
    const auto t0 = std::chrono::steady_clock::now();
    session.observe(seen);
    auto area = session.next_area();
    benchmark::DoNotOptimize(area);
    const auto t1 = std::chrono::steady_clock::now();
    if (queries > 0) allocs += g_allocations.load() - a0;  // the very first query warms up
    if (queries >= kWarmQueries) warm_allocs += g_allocations.load() - a0;
    us.push_back(std::chrono::duration<double, std::micro>(t1 - t0).count());
    ++queries;
  }
  std::sort(us.begin(), us.end());
  state.counters["p50_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
  state.counters["allocs_per_query"] = static_cast<double>(allocs) / static_cast<double>(queries - 1);
  state.counters["allocs_warm"] = static_cast<double>(warm_allocs) / static_cast<double>(queries - kWarmQueries);
}
BENCHMARK(BM_ObserveThenNextArea)->Unit(benchmark::kMicrosecond)->Iterations(20000);

// A search's first query in a home the predictor has not seen: restart() with another scene
// (which encodes its known objects whole), then observe() + next_area(), all timed. The
// steady state above reuses the home's encoding from search to search; this is the price of a
// new home (or of a changed map).
void BM_FirstQueryInANewHome(benchmark::State& state) {
  Rng rng(9);
  std::vector<runtime::SceneGraph> homes;
  for (int i = 0; i < 16; ++i) homes.push_back(scene_of(95, 55, rng));
  std::vector<runtime::Detection> seen = {runtime::Detection{"cup", 5, {1.f, 0.9f, 1.f}, false, -1}};
  runtime::SearchSession session(model(), homes[0], 3, {1 << 30, 0});
  std::vector<double> us;
  size_t k = 0;
  for (auto _ : state) {
    const runtime::SceneGraph& home = homes[++k % homes.size()];
    const auto t0 = std::chrono::steady_clock::now();
    session.restart(home, 3);
    session.observe(seen);
    auto area = session.next_area();
    benchmark::DoNotOptimize(area);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(us.begin(), us.end());
  state.counters["p50_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
}
BENCHMARK(BM_FirstQueryInANewHome)->Unit(benchmark::kMicrosecond)->Iterations(2000);

void BM_ModelLoad(benchmark::State& state) {
  const auto path = std::filesystem::temp_directory_path() / "gnnav_bench_model.safetensors";
  // The default vocabulary size (150 categories, like VG150) and a large one (5,000).
  write_file_atomically(path, model_bytes(static_cast<int>(state.range(0))));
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
BENCHMARK(BM_ModelLoad)->Unit(benchmark::kMillisecond)->Iterations(50)->Arg(150)->Arg(5000);

// The goal parser on one instruction with a typing error: the default shape (GloVe 100-d, hidden
// 64, 3 x 32, keys 32), a 609-word token table, 123 types and 100 lexicon words, random weights;
// a single model, and an ensemble of three (the build's default parser).
void BM_GoalParse(benchmark::State& state) {
  models::GoalModelConfig c;
  models::GoalModelFile m(c);
  for (int i = 0; i < 120; ++i) m.vocabulary.types["type" + std::to_string(i)] = "type" + std::to_string(i);
  m.vocabulary.types["bread"] = "bread";
  m.vocabulary.types["knife"] = "knife";
  m.vocabulary.types["countertop"] = "counter top";
  for (int i = 0; i < 100; ++i) m.vocabulary.lexicon["everyday" + std::to_string(i)] = "type" + std::to_string(i);
  m.vocabulary.defaults = {{"cut", "*", "knife"}};
  m.vocabulary.index();
  Rng rng(3);
  for (float& v : m.params.values) v = 0.2f * (rng.uniform_float() - 0.5f);
  m.ensemble.assign(static_cast<size_t>(state.range(0) - 1), m.params);
  for (auto& member : m.ensemble)
    for (float& v : member.values) v = 0.2f * (rng.uniform_float() - 0.5f);
  for (int i = 0; i < 600; ++i) m.tokens.push_back("word" + std::to_string(1000 + i));
  for (const char* w : {"cut", "bread", "knife", "counter", "top", "please", "the", "with", "on"})
    m.tokens.push_back(w);
  std::sort(m.tokens.begin(), m.tokens.end());
  m.token_vectors = models::Matrix<float>::Random(static_cast<Eigen::Index>(m.tokens.size()), 100);
  runtime::GoalParser parser = runtime::GoalParser::from_bytes(models::serialize_goal_model(m), "bench");
  std::vector<double> us;
  for (auto _ : state) {
    const auto t0 = std::chrono::steady_clock::now();
    auto g =
        parser.parse("Please cut the braed with the knife on the counter.");  // a typo: the slow path, one-edit search
    benchmark::DoNotOptimize(g);
    us.push_back(std::chrono::duration<double, std::micro>(std::chrono::steady_clock::now() - t0).count());
  }
  std::sort(us.begin(), us.end());
  state.counters["p50_us"] = us[us.size() / 2];
  state.counters["p99_us"] = us[std::min(us.size() - 1, us.size() * 99 / 100)];
}
BENCHMARK(BM_GoalParse)->Unit(benchmark::kMicrosecond)->Iterations(5000)->Arg(1)->Arg(3);

// A home's memory of 1,000 records (40 types, 60 places named like AI2-THOR ids, 25 days) saved
// (serialised, written to a temporary file, fsync'd, renamed) and loaded (read, checksum, parse).
runtime::HomeMemory thousand_records() {
  runtime::HomeMemory m(0x1234);
  for (int i = 0; i < 1000; ++i)
    m.add({"ObjectType" + std::to_string(i % 40), "CounterTop|+0" + std::to_string(i % 60) + ".25|+00.95|-01.50",
           static_cast<double>(i / 40), i % 4 ? runtime::MemoryKind::kFound : runtime::MemoryKind::kMissed});
  return m;
}

// In a directory of its own, as a robot keeps its memory (the atomic writer lists the directory
// for stale temporaries of the same name).
void BM_MemorySave(benchmark::State& state) {
  const auto dir = std::filesystem::temp_directory_path() / "gnnav_bench_memory";
  std::filesystem::create_directories(dir);
  const auto path = dir / "home.gnnm";
  const runtime::HomeMemory m = thousand_records();
  for (auto _ : state) runtime::save_home_memory(m, path);
  state.counters["records"] = static_cast<double>(m.size());
  state.counters["file_kB"] = static_cast<double>(std::filesystem::file_size(path)) / 1e3;
  std::filesystem::remove_all(dir);
}

void BM_MemorySerialize(benchmark::State& state) {
  const runtime::HomeMemory m = thousand_records();
  for (auto _ : state) {
    auto bytes = runtime::serialize_home_memory(m);
    benchmark::DoNotOptimize(bytes);
  }
}
BENCHMARK(BM_MemorySerialize)->Unit(benchmark::kMicrosecond)->Iterations(500);
BENCHMARK(BM_MemorySave)->Unit(benchmark::kMicrosecond)->Iterations(200);

void BM_MemoryLoad(benchmark::State& state) {
  const auto path = std::filesystem::temp_directory_path() / "gnnav_bench_memory_load.gnnm";
  runtime::save_home_memory(thousand_records(), path);
  for (auto _ : state) {
    auto m = runtime::load_home_memory(path, 0x1234);
    benchmark::DoNotOptimize(m);
  }
  std::filesystem::remove(path);
}
BENCHMARK(BM_MemoryLoad)->Unit(benchmark::kMicrosecond)->Iterations(500);

}  // namespace

BENCHMARK_MAIN();
