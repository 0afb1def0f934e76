#pragma once
// `gnnav eval search`: every method on the same object-search episodes in the AI2-THOR
// floorplans, scored by success rate and SPL per room type with 95% confidence intervals, as a
// Markdown table laid out like the paper's Table I and as JSON.
//
// Episode sets:
//   cos21-30  floorplans 21-30 of each room type (COS-POMDP's test scenes) with the 3 target
//             classes per room type of cos_pomdp/object_classes.json
//   all1-30   floorplans 1-30 of each room type with every pickupable class present
// For each (floorplan, target) `starts` start poses are drawn (a free cell and a heading,
// seeded by the floorplan, the target and the start's number, so every method gets the same).
// Pairs whose target instances are all inside closed containers, or out of reach, are skipped
// and counted.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "gnnav/eval/search_agents.h"
#include "gnnav/eval/search_episode.h"
#include "gnnav/runtime/search_picture.h"
#include "gnnav/runtime/runtime_model.h"

namespace gnnav::eval {

struct SearchBenchmarkOptions {
  std::string set = "cos21-30";                  // or "all1-30"
  std::vector<std::string> methods = {"gnn", "random"};
  int starts = 3;                                // start poses per (floorplan, target)
  int max_steps = 100;                           // actions per episode, Done included
  bool ideal_detection = false;
  uint64_t seed = 0;
  int threads = 0;                               // 0: one per core
  bool progress = true;
  std::string png_dir;                           // if set: pictures of the first episode per room type and method
};

struct MethodScore {
  int episodes = 0;
  double success_rate = 0, success_rate_ci95 = 0, spl = 0, spl_ci95 = 0;
};

struct EpisodeRecord {
  Episode episode;
  std::string method;
  EpisodeResult result;
};

struct SearchBenchmarkReport {
  SearchBenchmarkOptions options;
  std::map<std::string, std::map<std::string, MethodScore>> scores;  // method -> room type -> score
  std::vector<EpisodeRecord> records;
  int pairs = 0, skipped_hidden = 0, skipped_unreachable = 0, skipped_unmapped = 0;
  double seconds = 0;
};

// The methods this build knows ("gnn", "random").
const std::vector<std::string>& search_methods();

// `data` is ../shared/data/thor. Throws gnnav::Error for an unknown set or method, or missing files.
SearchBenchmarkReport run_search_benchmark(const runtime::RuntimeModel& model, const std::string& data, const SearchBenchmarkOptions& options);

// The picture of one episode: the grid, the known objects, the path, the target; with the
// GNN-Nav agent that ran it, its first ranking and the areas in visiting order.
runtime::SearchPicture episode_picture(const SearchWorld& world, const Episode& episode, const std::string& method,
                                       const EpisodeResult& result, const GnnAgent* agent);

std::string search_benchmark_json(const SearchBenchmarkReport& report);
std::string search_benchmark_markdown(const SearchBenchmarkReport& report);

}  // namespace gnnav::eval
