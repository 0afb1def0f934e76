#pragma once
// `gnnav eval prior`: the relationship prior on its own, without driving. For each floorplan of
// a range and each pickupable type T that has a furniture parent (an object among its
// parentReceptacles that is furniture or a fixture, known_map.h's is_stationary, not the
// Floor), every prior
// (area_priors.h) ranks the scene's known objects for T (known_map.h) as the searcher's would
// at its first start pose, before it has detected anything (nearest: by the drive from there). The order of the objects
// gives an order of their types (each type at its first object). The right types are the fixed
// types that hold an instance of T. Reported per room type and overall: hit@1 and hit@3 (the
// first right type within the first 1 or 3 types) and MRR (the mean of 1 / its rank). With
// `popular` among the orderings, the hard cases too ("hard_<room>", "hard_overall"): those
// whose first type by popularity is not a right one, where only knowing the target helps.
//
// gnn ranks by the model's share alone here (no drive is weighed), gnn-prior and gnn-noupdate
// rank as it and are left out; shuffle is the mean over
// `shuffle_draws` random orders. Cases whose target does not map onto the model, or whose right
// types are all excluded from the known map, are skipped for every ordering and counted.
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "gnnav/common/json_writer.h"
#include "gnnav/eval/reliability.h"
#include "gnnav/runtime/runtime_model.h"

namespace gnnav::eval {

struct PriorBenchmarkOptions {
  std::string floorplans = "21-30";  // floorplans.h: LO-HI of each room type
  std::vector<std::string> orderings = {"gnn", "shuffle", "nearest", "vg-count", "vg-support", "popular", "oracle"};
  int shuffle_draws = 20;
  uint64_t seed = 0;                            // the start poses, as `eval search --seed`
  std::string vectors, counts, support_counts;  // as `eval search`
};

struct PriorScore {
  double hit1 = 0, hit3 = 0, mrr = 0;
  int cases = 0;
  void to_json(JsonWriter& j) const;  // the report's priors.ORDERING.ROOM object
};

struct PriorCase {
  std::string scene, room_type, target;
  std::vector<std::string> right;           // fixed types holding an instance of the target
  std::map<std::string, double> rank;       // ordering -> rank of the first right type (mean over draws)
  std::map<std::string, PriorScore> score;  // ordering -> this case's hit@1, hit@3, 1/rank (means over draws)
  std::map<std::string, std::vector<std::string>> order;  // ordering -> its type order (the first draw)
  std::map<std::string, std::vector<double>> shares;      // ordering -> each type's share, in that order
  void to_json(JsonWriter& j) const;                      // one object of the report's cases (without `score`)
};

struct PriorBenchmarkReport {
  PriorBenchmarkOptions options;
  // ordering -> room type, "overall", "hard_<room type>" or "hard_overall" -> score
  std::map<std::string, std::map<std::string, PriorScore>> priors;
  std::vector<PriorCase> cases;
  int skipped_unmapped = 0, skipped_not_known = 0, skipped_no_start = 0;
  std::map<std::string, std::string> vg_support_matches;  // vg-support: THOR type -> "VG name (how)"
  std::map<std::string, Reliability> calibration;         // ordering -> its shares' reliability (reliability.h)
  double seconds = 0;
};

// `data` is ../shared/data/thor. Throws gnnav::Error for a bad range or ordering, or missing files.
PriorBenchmarkReport run_prior_benchmark(const runtime::RuntimeModel& model, const std::string& data,
                                         const PriorBenchmarkOptions& options);

// The JSON report: written from the structs above (their to_json()); nothing in C++ reads it back
// (the Python tests do), so there is no from_json.
std::string prior_benchmark_json(const PriorBenchmarkReport& report);
std::string prior_benchmark_markdown(const PriorBenchmarkReport& report);

}  // namespace gnnav::eval
