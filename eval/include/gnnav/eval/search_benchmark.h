#pragma once
// `gnnav eval search`: every method on the same object-search episodes in the AI2-THOR
// floorplans, scored by one rule (search_episode.h): success rate, SPL and the steps of the
// successful episodes per room type, with 95% confidence intervals, as a Markdown table laid out
// like the paper's Table I and as JSON.
//
// sim::Episode sets (floorplans.h): cos21-30, COS-POMDP's test floorplans with the 3 target classes
// per room type of cos_pomdp/object_classes.json; cosLO-HI the same targets on other floorplans
// (cos1-20 to choose and tune); allLO-HI every pickupable class present. For each (floorplan,
// target) `starts` start poses are drawn (a free cell and a heading, seeded by the floorplan,
// the target and the start's number, so every method gets the same). Pairs whose target
// instances are all inside closed containers, out of reach, or whose target does not map onto
// the model are skipped for every method, and counted.
//
// Methods: the product's searcher (runtime/search/searcher.h) with each prior (area_priors():
// gnn, the product, and its ablations gnn-prior, gnn-noupdate, shuffle, nearest, vg-count,
// vg-support, oracle, truth), random, greedy (Greedy-NBV), target-pomdp, cos-pomdp
// (correlations measured in the floorplan itself) and cos-pomdp-est (pooled over floorplans
// 1-20 of the room type, leaving the floorplan out). What the robot knows is known_map.h's rule
// for every method; the searcher's verification is part of the product (and its ablations);
// with `confirmations` > 0 every method is wrapped in the same ConfirmationGuard as well.
//
// Paired statistics. Every method runs the same episodes, so each is compared with the product
// episode by episode: the mean of (method - product) in success and SPL, per room type and
// overall, with a 95% interval from a bootstrap over the episodes (resampled in pairs); an
// interval that spans zero is "within noise".
#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "gnnav/common/json_writer.h"
#include "gnnav/eval/search_agents.h"
#include "gnnav/runtime/room_prior.h"
#include "gnnav/runtime/runtime_model.h"
#include "gnnav/runtime/search_picture.h"
#include "gnnav/runtime/searcher.h"
#include "gnnav/sim/search_episode.h"

namespace gnnav::eval {

struct SearchBenchmarkOptions {
  std::string set = "cos21-30";
  // Whole homes instead of single floorplans (sim/home_world.h): "cos21-30", "all1-20", ...; each
  // episode's room type is then its target's room (COS-POMDP's list it came from, or where the
  // first instance stands), so the per-room tables are per target room.
  std::string homes;
  // What a whole home asks of the searcher when the caller leaves it, chosen on homes 1-20
  // (docs/eval.md, "Whole homes"): a budget of 300 actions (where reading the answer reaches
  // 90% success) and a prior weight of 0.5 (with the rooms weighed, the product's best SPL of
  // 0.25, 0.5, 0.75 and 1; a wrong room costs a walk, so the shares count more than in one room).
  static constexpr int kHomeMaxSteps = 300;
  static constexpr double kHomePriorWeight = 0.5;
  std::vector<std::string> methods = {"gnn", "random"};
  int starts = 3;  // start poses per (floorplan, target)
  // The product's searcher; its max_steps is every method's budget (actions per episode, Done
  // included).
  runtime::SearcherOptions searcher;
  std::string detector_profile;  // the detector's rates (CSV); default DATA/cos_pomdp/detector_params.csv
  bool ideal_detection = false;
  int confirmations = 0;  // 0: no guard; k: ConfirmationGuard(k) on every method
  uint64_t seed = 0;
  int threads = 0;  // 0: one per core
  bool progress = true;
  std::string png_dir;  // if set: pictures of the first episode per room type and method
  std::string vectors;  // word-vector cache: GloVe mapping of types the model lacks
  // Word-vector cache for gnn's P(room | target) in homes (runtime/search/room_prior.h); empty:
  // the rooms are not weighed. The CLI gives the build's cache in homes.
  std::string room_vectors;
  runtime::RoomPriorOptions rooms;
  std::string counts;           // vg-count's table; default DATA/../vg/vg_thor101_pair_counts.tsv
  std::string support_counts;   // vg-support's; default DATA/../vg/vg150_train_triplet_counts.tsv
  std::string product = "gnn";  // the method the paired differences are taken against
  int bootstrap = 2000;         // resamples for the paired intervals
};

struct MethodScore {
  int episodes = 0, successes = 0;
  double success_rate = 0, success_rate_ci95 = 0, spl = 0, spl_ci95 = 0;
  double mean_steps_success = 0, mean_steps_success_ci95 = 0;  // over the successful episodes
  void to_json(JsonWriter& j) const;                           // the report's methods.METHOD.ROOM object
};

// Why an episode failed, one cause each:
//   wrong_done     the method said Done with no target instance in view within reach
//   out_of_steps   the budget ran out after the target had been detected
//   never_detected the budget ran out; the target was in the detector's view at some step but
//                  never detected
//   never_in_view  the budget ran out and no target instance was ever in the detector's view
const std::vector<std::string>& failure_causes();
std::string failure_cause(const sim::EpisodeResult& r);  // "" for a success

struct EpisodeRecord {
  sim::Episode episode;
  std::string method;
  sim::EpisodeResult result;
  int known_objects = 0;              // the size of the known map (known_map.h)
  bool target_known = false;          // the known map holds an object of the target's type or category
  bool target_on_known = false;       // a target instance rests in or on a known object (its parentReceptacles)
  void to_json(JsonWriter& j) const;  // one object of the report's episodes
};

// A method against the product on the same episodes: the mean of (method - product), with the
// bootstrap's 95% interval [lo, hi].
struct PairedDifference {
  int episodes = 0;
  double success = 0, success_lo = 0, success_hi = 0;
  double spl = 0, spl_lo = 0, spl_hi = 0;
  void to_json(JsonWriter& j) const;  // the report's paired.METHOD.ROOM object
};

struct SearchBenchmarkReport {
  SearchBenchmarkOptions options;
  std::map<std::string, std::map<std::string, MethodScore>> scores;  // method -> room type -> score
  // method -> room type (and "all") -> against options.product; the product itself is left out
  std::map<std::string, std::map<std::string, PairedDifference>> paired;
  // method -> room type (and "all") -> failure cause -> episodes
  std::map<std::string, std::map<std::string, std::map<std::string, int>>> failures;
  std::vector<EpisodeRecord> records;
  int pairs = 0, skipped_hidden = 0, skipped_unreachable = 0, skipped_unmapped = 0;
  std::vector<std::string> unmapped_targets;  // "FloorPlan401 Faucet", ...
  std::vector<std::string> fixture_targets;   // target types that are fixtures themselves (their instances are unknown)
  std::map<std::string, std::string> mapping;  // every AI2-THOR type -> its model category ("" when it does not map)
  double seconds = 0;
};

// Success rate, SPL and the steps of the successful episodes, with 95% intervals.
MethodScore score_episodes(const std::vector<const sim::EpisodeResult*>& results);
// The paired difference of `method` against `product` over the same episodes (same order), with
// a percentile bootstrap of `resamples` draws from `seed`.
PairedDifference paired_difference(const std::vector<const sim::EpisodeResult*>& method,
                                   const std::vector<const sim::EpisodeResult*>& product, int resamples, uint64_t seed);
// The same from the per-episode differences (method minus product) of success (-1, 0, 1) and SPL.
PairedDifference paired_difference(const std::vector<double>& success, const std::vector<double>& spl, int resamples,
                                   uint64_t seed);
// COS-POMDP's classes per room type (DATA/cos_pomdp/object_classes.json): the targets and the
// correlated classes (the detector's false positives are of both).
struct CosClasses {
  std::vector<std::string> target, corr;
};
std::map<std::string, CosClasses> cos_classes(const std::filesystem::path& data);
// The target types of one world's episodes: COS-POMDP's targets for its room type, or with
// `every_pickupable` each pickupable type in the scene (sorted).
std::vector<std::string> episode_targets(const std::map<std::string, CosClasses>& classes,
                                         const sim::SearchWorld& world, bool every_pickupable);
// The same with each target's room type: the world's for a single floorplan; in a home, the room
// type whose COS-POMDP list holds it, or (every pickupable) the room its first instance stands in.
std::vector<std::pair<std::string, std::string>> episode_targets_by_room(
    const std::map<std::string, CosClasses>& classes, const sim::SearchWorld& world, bool every_pickupable);

// The false positives a world's detector draws: its room type's targets and correlated classes;
// in a home every room type's, each class once.
std::vector<std::string> false_positive_classes(const std::map<std::string, CosClasses>& classes,
                                                const sim::SearchWorld& world);

// The methods this build knows.
const std::vector<std::string>& search_methods();

// `data` is ../shared/data/thor. Throws gnnav::Error for an unknown set or method, or missing files.
SearchBenchmarkReport run_search_benchmark(const runtime::RuntimeModel& model, const std::string& data,
                                           const SearchBenchmarkOptions& options);

// The picture of one episode: the grid, the known objects, the path, the target; with the
// searcher that ran it, its first ranking and the areas in visiting order.
runtime::SearchPicture episode_picture(const sim::SearchWorld& world, const sim::Episode& episode,
                                       const std::string& method, const sim::EpisodeResult& result,
                                       const std::vector<int>& known, const SearcherAgent* agent);

// Fills the report's scores, paired differences and failures from its records.
void score_report(SearchBenchmarkReport& report);

// The JSON report: written from the structs above (their to_json()); nothing in C++ reads it back
// (the Python tests do), so there is no from_json.
std::string search_benchmark_json(const SearchBenchmarkReport& report);
std::string search_benchmark_markdown(const SearchBenchmarkReport& report);

}  // namespace gnnav::eval
