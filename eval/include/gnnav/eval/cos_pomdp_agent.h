#pragma once
// The COS-POMDP and Target-POMDP baselines (Zheng et al., "Towards Optimal Correlational
// Object Search", zkytony/cos-pomdp), re-implemented on the simulator:
//   belief         TargetBelief (exact histogram over the obstacle cells; COS-POMDP multiplies
//                  in the correlated classes, Target-POMDP only the target)
//   hierarchy      a topological map: the robot's place plus 20 places sampled from the belief
//                  (mapped onto reachable cells), at least 4 cells apart, each joined to its 4
//                  nearest; rebuilt when its places hold less than half the belief
//   actions        MoveTopo(neighbour place), Stay (look around here), Done
//   rewards        Done +R if the target is within 0.8 m (3.2 cells) and in line of sight and
//                  range, else -R; MoveTopo -max(path cells, 1); Stay -1. R is the published 100
//                  in every single room; in a whole home, where crossing the map costs more
//                  than a wrong Done and the planner would give up at once, R = 2 (width +
//                  height) of the grid in cells, if more than 100
//   planner        POUCT, 150 simulations, depth 20, discount 0.95, exploration constant 100,
//                  COS-POMDP's rollout policy (prefer Done when it succeeds, the move that
//                  brings the robot closer to the target's place, Stay when it would see the
//                  target); it plans again when the current macro action completes (a
//                  MoveTopo's last step, or the one step of a Stay) or the map is rebuilt
// Departures from the published code, each for want of what it needs (docs/eval.md): planning
// simulates only the target's detection (correlated objects update the real belief, not the
// search tree); Stay turns towards the most likely cell in range (the published 3-D local
// search is not released); the histogram is updated exactly, not by the published 200-cell
// approximation.
#include <optional>
#include <string>
#include <vector>

#include "gnnav/common/random.h"
#include "gnnav/eval/cell_distances.h"
#include "gnnav/eval/search_agents.h"
#include "gnnav/eval/target_belief.h"

namespace gnnav::eval {

struct PouctOptions {
  int simulations = 150;
  int max_depth = 20;
  double discount = 0.95;
  double exploration = 100;
  double done_reward = 100;  // R; in a whole home CosPomdpAgent raises it to the map's scale (the header)
};

class CosPomdpAgent : public sim::SearchAgent {
 public:
  // `correlated` empty: Target-POMDP.
  CosPomdpAgent(const sim::SearchWorld& world, const std::string& target, runtime::DetectorRates target_detection,
                std::vector<TargetBelief::Correlated> correlated, uint64_t seed, PouctOptions options = {});
  std::optional<runtime::Action> act(const sim::Observation& observation) override;
  const TargetBelief& belief() const { return belief_; }

 private:
  struct Place {
    runtime::Cell cell;
    std::vector<int> neighbours;
  };
  class Planner;  // one POUCT search (the .cpp); reads the map and the belief, draws from rng_
  void build_map(const runtime::Pose& pose);  // samples the places, then connect()
  void index_free_cells();                    // free_cells_ and nearest_free_, once
  void connect();                             // edges, path lengths, what each place sees
  double map_mass() const;
  std::vector<int> bfs_cells(runtime::Cell from) const;  // path length in cells to every grid cell (-1: unreachable)
  int choose(const runtime::Pose& pose);                 // POUCT; returns an action code (see .cpp)
  std::optional<runtime::Action> execute(int action, const runtime::Pose& pose);

  const sim::SearchWorld& world_;
  std::string target_;
  runtime::DetectorRates detection_;
  TargetBelief belief_;
  PouctOptions options_;
  Rng rng_;
  uint64_t map_seed_;
  CellDistances cell_distance_;
  std::vector<Place> places_;
  std::vector<std::vector<int>> place_dist_;  // path cells between places
  std::vector<std::vector<char>> sees_;       // place x support cell: line of sight within range
  std::vector<std::vector<char>> reaches_;    // place x support cell: Done there would succeed
  std::vector<int> nearest_place_;            // support cell -> place nearest (by path)
  std::vector<runtime::Cell> free_cells_;     // the grid's free cells, row-major
  std::vector<size_t> nearest_free_;          // support cell -> the free cell nearest it (first of ties)
  int goal_ = -1;                             // the place being driven to
  std::vector<runtime::Action> plan_;
  size_t next_ = 0;
};

}  // namespace gnnav::eval
