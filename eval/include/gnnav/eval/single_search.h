#pragma once
// One object search in one floorplan, as `gnnav search` runs it and as the benchmark runs each
// of its episodes: the simulator's world and detector (gnnav::sim), a drawn start, and the
// product's searcher with the learned prior (method "gnn"). The front end only prints what
// came of it, so the command and the benchmark cannot wire the simulator differently.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <string>

#include "gnnav/eval/search_agents.h"
#include "gnnav/runtime/label_mapper.h"
#include "gnnav/runtime/room_prior.h"
#include "gnnav/runtime/runtime_model.h"
#include "gnnav/runtime/searcher.h"
#include "gnnav/sim/search_episode.h"
#include "gnnav/sim/search_world.h"

namespace gnnav::eval {

struct SingleSearchOptions {
  std::string scene;      // thor/scenes/FloorPlanN.json
  std::string reachable;  // empty: reachable/ beside the scene's scenes/ folder
  // Instead of one scene: the whole home N (1-30, sim/home_world.h) from the data directory
  // (thor/: its scenes/ and reachable/).
  int home = 0;
  std::string data;
  std::string target;  // the AI2-THOR type to find
  runtime::SearcherOptions searcher;
  // Noisy detection from this profile (CSV, the COS-POMDP table's format), false positives of
  // the target's class and the room's included; empty: ideal detection within ideal_range_m.
  std::string detector_profile;
  double ideal_range_m = 1.5;  // an ideal detector that sees 1.5 m
  uint64_t seed = 0;           // the start pose's and the detector's
  bool keep_trace = false;     // the agent keeps every frame (SearcherAgent::trace)
  // In a home: the word-vector cache for the prior's P(room | target) (room_prior.h); empty:
  // the rooms are not weighed.
  std::string room_vectors;
  runtime::RoomPriorOptions rooms;
};

// What one search did; the world and the agent are kept for the front end's printing.
struct SingleSearch {
  std::unique_ptr<sim::SearchWorld> world;
  sim::Episode episode;
  std::unique_ptr<SearcherAgent> agent;
  sim::EpisodeResult result;
  runtime::LabelMapping target;  // the target as the model knows it
  bool target_visible = true;    // false: every object of the type is inside a closed container
};

// Throws gnnav::Error naming the file for a missing reachable grid, a target the floorplan
// lacks or the model cannot map, and a floorplan without a free start cell.
SingleSearch run_single_search(const SingleSearchOptions& options, const runtime::RuntimeModel& model,
                               const runtime::LabelMapper& mapper);

}  // namespace gnnav::eval
