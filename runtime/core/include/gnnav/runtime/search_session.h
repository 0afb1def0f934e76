#pragma once
// One search for one target: the known objects, the areas already searched, the budget.
//   next_area()        the best candidate (a stationary object) not searched yet, or none;
//   observe(detections) adds what the robot saw at that area (objects and their joins) and
//                      predicts again; a detection of the target ends the search.
//   record_steps(n)    the primitive actions the caller spent getting there (MoveAhead,
//                      RotateLeft, RotateRight); the search ends when the budget is used.
#include <optional>
#include <string>
#include <vector>

#include "gnnav/runtime/home_memory.h"
#include "gnnav/runtime/link_predictor.h"

namespace gnnav::runtime {

struct SearchOptions {
  int max_steps = 100;  // primitive actions, as in COS-POMDP's setting
  int max_areas = 0;    // 0: as many areas as there are candidates
  // next_area(cost): what searching an area costs beyond getting there (looking around, in
  // the caller's cost unit), so a near area is not worth any probability: chosen on floorplans
  // 1-20 (docs/eval.md).
  double look_cost = 4.0;
  // Throws gnnav::Error naming the option: max_steps >= 1, max_areas >= 0, look_cost a positive
  // finite number. SearchSession's constructor calls it.
  void validate() const;
};

struct Detection {
  std::string label;
  int32_t category = -1;  // mapped by the caller (LabelMapper); -1 when it does not map
  Eigen::Vector3f position = Eigen::Vector3f::Zero();
  bool stationary = false;  // a newly seen piece of furniture becomes a candidate too
  int parent = -1;
};

class SearchSession {
 public:
  // `scene` holds the known objects; `target_category` is a vocabulary index.
  SearchSession(const RuntimeModel& model, SceneGraph scene, int32_t target_category, SearchOptions options = {});

  // Ranks by the home's memory too (home_memory.h): each candidate's share becomes the
  // posterior belief that `target_label` rests there, with the prior's shares as pseudo-counts,
  // at day `day`. An empty memory, or one with no record of the target at these places, ranks
  // exactly as without. The session also records what it sees for the memory
  // (memory_records()). `memory` must outlive the session; restart() detaches it. With a memory
  // a query allocates (the belief); without one it does not.
  void use_memory(const HomeMemory& memory, std::string target_label, double day);
  // What this search saw, for HomeMemory::add: a find for every detection at a place, and a miss
  // for each area observed after next_area() chose it, for the target and what memory expected
  // there, when not seen there. Empty without use_memory().
  std::vector<MemoryRecord> memory_records() const;

  // A new search (another scene or target) that keeps the model's bound parameters and the
  // predictor's memory. The session (here and in the constructor) encodes the scene's known
  // objects once and keeps the encoding (LinkPredictor::keep_known): a later search whose scene
  // starts with the same objects, as every search in one home does, skips that, and its first
  // query is as fast as the rest.
  void restart(SceneGraph scene, int32_t target_category);

  // The best area not searched yet (marked as being searched), or nullopt when the search is
  // over (found, out of steps or areas, or no candidate left).
  std::optional<Ranked> next_area();
  // The same, by expected progress per cost: the unsearched candidate with the largest
  //   share / (cost[id] + SearchOptions::look_cost),
  // the chance that the target is there over what looking there costs. cost[id] is what getting
  // to scene object id costs from where the robot is now (drive steps or metres, from the
  // caller's planner), for every id the scene has (ids beyond cost.size() take the mean of the
  // others). The robot's next area is then the one it expects to finish the search soonest,
  // not the likeliest one across the house.
  std::optional<Ranked> next_area(const std::vector<double>& cost);
  // Every stationary candidate not searched yet, ranked now (best first): what next_area()
  // chooses from, for a caller that chooses by its own rule (runtime::Searcher).
  const std::vector<Ranked>& rank_candidates();
  // What the robot saw at the current area. Returns true when the target was among it.
  bool observe(const std::vector<Detection>& detections);
  void record_steps(int steps) { steps_ += steps; }

  bool found() const { return found_; }
  bool done() const;
  int steps() const { return steps_; }
  const std::vector<int>& visited() const { return visited_; }     // object ids, in order
  const std::vector<Ranked>& ranking() const { return ranking_; }  // the latest, best first
  const SceneGraph& scene() const { return scene_; }

 private:
  void predict();
  void apply_memory();
  void reserve_ahead();
  LinkPredictor predictor_;
  SceneGraph scene_;
  int32_t target_;
  SearchOptions options_;
  std::vector<bool> searched_;
  std::vector<int> visited_, candidates_;
  std::vector<Ranked> ranking_;
  bool found_ = false, stale_ = true;
  const HomeMemory* memory_ = nullptr;
  std::optional<MemoryRecorder> recorder_;
  std::vector<std::string> places_;  // memory: the ranked candidates' place keys
  std::vector<double> shares_;
  double memory_day_ = 0;
  int steps_ = 0;
};

}  // namespace gnnav::runtime
