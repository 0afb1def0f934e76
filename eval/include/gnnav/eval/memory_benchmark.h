#pragma once
// `gnnav eval memory`: days in one home. For each floorplan, `days` layouts of the same home
// (home_layouts.h: day 0 as AI2-THOR has it, then objects moved from day to day). Each day the
// same searches run twice on identical episodes: by the GNN-Nav agent (`gnn`) without memory,
// and by the same agent ranking with the home's memory (runtime::HomeMemory) of days 0..k-1.
// What the memory agent sees on day k (every detection at a place, and the places it looked at
// closely, within the success distance and in view, without the target or what memory expected
// there) is added to the home's memory after day k, as one day's records.
//
// A layout whose furniture differs from its home's (its fingerprint, runtime::home_fingerprint)
// is another home: its memory agent runs without memory, and what it sees is not remembered.
// Day 0 with memory is the search without it: the memory is empty.
//
// Scores per method, room type and day: success rate, SPL, and the mean steps of all episodes
// (the budget for a failure), by the one rule of search_episode.h.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "gnnav/common/json_writer.h"
#include "gnnav/eval/search_benchmark.h"
#include "gnnav/runtime/home_memory.h"
#include "gnnav/runtime/runtime_model.h"
#include "gnnav/runtime/searcher.h"
#include "gnnav/sim/home_layouts.h"

namespace gnnav::eval {

struct MemoryBenchmarkOptions {
  std::string floorplans = "21-30";  // sim::floorplan_range(); choose and tune on 1-20
  // Whole homes instead (sim/home_world.h): a range of homes, "21-30"; each day every room of the
  // home has that day's layout, and every target is searched in the whole home (its room type
  // in the report is its room's). all_targets chooses the targets as for single floorplans.
  std::string homes;
  std::string room_vectors;  // in homes: the prior's P(room | target) (room_prior.h); empty: not weighed
  runtime::RoomPriorOptions rooms;
  int days = 5;
  int starts = 3;                     // start poses per (floorplan, target), the same every day
  runtime::SearcherOptions searcher;  // the product's searcher: its max_steps is the budget, its
                                      // memory_sightings what a find needs to be remembered
  bool all_targets = false;           // every pickupable type, not COS-POMDP's three per room type
  bool ideal_detection = false;
  // The memory after day k is day k's true layout: every object, hidden or not, at the place it
  // was, and every place's misses for what it did not hold. No memory of past days can know
  // more, so the memory method's scores are then a bound on what memory can buy this agent.
  bool oracle_memory = false;
  int confirmations = 0;      // 0: no guard; k: ConfirmationGuard(k) on both methods, as eval search --confirm
  uint64_t seed = 0;          // episodes (start poses)
  sim::LayoutOptions layout;  // the generator (its seed, the move probability)
  std::string layouts;        // read DIR/FloorPlanN_epK.json instead of generating
  std::string write_layouts;  // write the generated layouts there
  runtime::HomeMemoryOptions memory;
  std::string vectors;   // word-vector cache (GloVe mapping of types the model lacks)
  int threads = 0;       // 0: one per core
  int bootstrap = 2000;  // resamples of the paired intervals
  bool progress = true;
};

struct DayScore {
  double success_rate = 0, spl = 0, mean_steps = 0;
  int episodes = 0;
  void to_json(JsonWriter& j, int day) const;  // one object of the report's methods.METHOD.ROOM array
};

struct MemoryEpisodeRecord {
  std::string method, scene, room_type, target;
  int day = 0, start = 0;
  bool success = false;
  double spl = 0;
  int steps = 0;
  void to_json(JsonWriter& j) const;  // one object of the report's episodes
};

struct MemoryBenchmarkReport {
  MemoryBenchmarkOptions options;
  // method ("memory", "no-memory") -> room type (and "all") -> day -> score
  std::map<std::string, std::map<std::string, std::vector<DayScore>>> scores;
  // room type (and "all") -> day -> memory minus no-memory on the same episodes, with 95%
  // intervals (a bootstrap over the episode pairs); and the same pooled over days 3 and later
  std::map<std::string, std::vector<PairedDifference>> paired;
  std::map<std::string, PairedDifference> paired_late;
  std::vector<MemoryEpisodeRecord> records;
  std::vector<std::string> refused;              // "FloorPlan21 day 2": a layout of another home
  std::map<std::string, size_t> memory_records;  // per floorplan: records in its memory at the end
  double seconds = 0;
};

inline const std::vector<std::string>& memory_methods() {
  static const std::vector<std::string> m = {"no-memory", "memory"};
  return m;
}

// `data` is ../shared/data/thor. Throws gnnav::Error for bad options or missing files.
MemoryBenchmarkReport run_memory_benchmark(const runtime::RuntimeModel& model, const std::string& data,
                                           const MemoryBenchmarkOptions& options);

// The JSON report: written from the structs above (their to_json()); nothing in C++ reads it back
// (the Python tests do), so there is no from_json.
std::string memory_benchmark_json(const MemoryBenchmarkReport& report);
std::string memory_benchmark_markdown(const MemoryBenchmarkReport& report);
// SPL against the day, one panel per room type, both methods. Atomic write.
void write_memory_chart(const std::string& png, const MemoryBenchmarkReport& report);

}  // namespace gnnav::eval
