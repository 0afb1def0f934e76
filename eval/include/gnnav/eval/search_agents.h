#pragma once
// The object-search methods the benchmark compares, as SearchAgents (search_episode.h).
//
// SearcherAgent (GNN-Nav, and its ablations): the runtime's Searcher (runtime/search/
// searcher.h), the very class the robot runs, driven by the simulator. The robot knows the
// home's furniture and fixtures (known_map.h); a prior (area_priors.h) gives their shares; the
// searcher chooses where to look, drives there, verifies a sighting and says Done. The agent
// only converts the simulator's detections into the runtime's and its decisions into actions.
//
// RandomAgent: a uniformly random action each step; Done when a detection of the target is
// within the success distance.
//
// ConfirmationGuard: wraps any agent. The benchmark offers it to every method or to none.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gnnav/common/random.h"
#include "gnnav/eval/area_priors.h"
#include "gnnav/runtime/grid_planner.h"
#include "gnnav/runtime/searcher.h"
#include "gnnav/sim/known_map.h"
#include "gnnav/sim/search_episode.h"

namespace gnnav::eval {

// Whether a detection of `target` in the observation is within the success distance.
bool target_detected_in_reach(const sim::SearchWorld& world, const sim::Observation& obs, const std::string& target);

// Actions from `from` to a viewpoint of the point xz: a free cell within max_m of it, facing
// it, with line of sight in the world (runtime::viewpoints, then A*); empty with false if none.
bool plan_to_view(const sim::SearchWorld& world, const runtime::Pose& from, std::array<double, 2> xz, double max_m,
                  std::vector<runtime::Action>& actions);

// One frame of a search as the searcher saw it and what it decided (`gnnav search --trace`, and
// the replay test that drives the same frames through Python, serve and ROS).
struct TraceStep {
  runtime::Pose pose;
  std::vector<sim::SeenObject> detections;
  runtime::SearchDecision decision;
};

class SearcherAgent : public sim::SearchAgent {
 public:
  // `known`: the THOR indices of the known objects, in the order of the map's and the prior's.
  SearcherAgent(const sim::CategoryOf& categories, std::vector<int> known, std::unique_ptr<runtime::Searcher> searcher);
  std::optional<runtime::Action> act(const sim::Observation& observation) override;

  const runtime::Searcher& searcher() const { return *searcher_; }
  runtime::Searcher& searcher() { return *searcher_; }
  const std::vector<int>& known() const { return known_; }  // THOR object indices
  // The THOR object index of a searcher area (scene id), or -1 for one found during the search.
  int thor_object(int area) const;
  void keep_trace(bool on) { tracing_ = on; }
  const std::vector<TraceStep>& trace() const { return trace_; }

 private:
  const sim::CategoryOf& categories_;
  std::vector<int> known_;
  std::unique_ptr<runtime::Searcher> searcher_;
  bool tracing_ = false;
  std::vector<TraceStep> trace_;
};

// The product's searcher with the prior `method` (area_priors()) on the world's known map for
// the target; `map`, when given, is the one sim::make_search_map() makes for it (a benchmark shares
// one between the episodes of a floorplan and target), else it is made here with `rates`.
std::unique_ptr<SearcherAgent> make_searcher_agent(const std::string& method, PriorInputs inputs,
                                                   const runtime::SearcherOptions& options,
                                                   const runtime::DetectorRates& rates,
                                                   std::shared_ptr<const runtime::SearchMap> map = nullptr);

class RandomAgent : public sim::SearchAgent {
 public:
  RandomAgent(const sim::SearchWorld& world, const std::string& target, uint64_t seed)
      : world_(world), target_(target), rng_(seed) {}
  std::optional<runtime::Action> act(const sim::Observation& observation) override;

 private:
  const sim::SearchWorld& world_;
  std::string target_;
  Rng rng_;
};

// A confirmation guard around any agent: its Done is let through only when the target was
// detected within the success distance, at nearly one place (0.5 m), in each of the last
// `sightings` observations the agent acted on. Otherwise the guard looks again (RotateLeft, then
// RotateRight back to the same pose, two actions the agent does not see) and the agent acts on
// the view it returns to. The same guard, with the same count, wraps every method or none.
class ConfirmationGuard : public sim::SearchAgent {
 public:
  ConfirmationGuard(const sim::SearchWorld& world, std::unique_ptr<sim::SearchAgent> inner, std::string target,
                    int sightings);
  std::optional<runtime::Action> act(const sim::Observation& observation) override;
  sim::SearchAgent& inner() { return *inner_; }

 private:
  const sim::SearchWorld& world_;
  std::unique_ptr<sim::SearchAgent> inner_;
  std::string target_;
  int sightings_;
  std::vector<std::vector<std::array<double, 2>>> history_;  // target detections in reach, per observation acted on
  int looking_ = 0;                                          // 1: turned away, 0: not looking again
};

}  // namespace gnnav::eval
