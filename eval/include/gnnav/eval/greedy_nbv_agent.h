#pragma once
// The Greedy-NBV baseline (after Zeng et al., "Semantic Linking Maps for Active Visual Object
// Search", as COS-POMDP's code implements it): 100 weighted particles for the target, weighted
// by the same observation model as COS-POMDP (TargetBelief::likelihood), and 100 for each
// correlated class, weighted by its own detector. Each time it needs a goal it samples 10
// viewpoints (a target particle by weight, the reachable cell nearest it, facing it) and
// drives to the best by
//   score = w_target + alpha / (sigma * atan(nav_dist)) + beta * max_i(b_i(in view) Pr(s_i | s_t))
// with alpha = 0.1, beta = 0.4, sigma = 0.5, w_target the belief mass of the sampled particle's
// cell (the published particles are condensed: one weight per location), nav_dist the path
// length in cells and b_i(in view)
// the weight of class i's particles it would see there that are correlated with the sampled
// target cell. Done when the most likely cell holds more than 0.2 of the target's weight, is
// within 0.8 m, and the robot faces it within 15 degrees.
// The published code drives to the last sampled viewpoint instead of the best (the best score
// is never updated and the goal is built from the loop variable); this is the intended version.
// It also turns the viewpoint towards the target as seen from the robot's current cell; here the
// viewpoint faces the target from where it stands.
#include <optional>
#include <string>
#include <vector>

#include "gnnav/common/random.h"
#include "gnnav/eval/cell_distances.h"
#include "gnnav/eval/search_agents.h"
#include "gnnav/eval/target_belief.h"

namespace gnnav::eval {

class GreedyNbvAgent : public sim::SearchAgent {
 public:
  // `prior`: the target's initial belief over TargetBelief's support cells (empty: uniform), as
  // the published agent's optional prior.
  GreedyNbvAgent(const sim::SearchWorld& world, const std::string& target, runtime::DetectorRates target_detection,
                 std::vector<TargetBelief::Correlated> correlated, uint64_t seed, std::vector<double> prior = {});
  std::optional<runtime::Action> act(const sim::Observation& observation) override;
  // The viewpoint it would drive to from `pose` (the best of the sampled ones), if any.
  std::optional<runtime::Pose> best_viewpoint(const runtime::Pose& pose);
  const TargetBelief& model() const { return model_; }

 private:
  struct Particles {
    std::vector<int> cell;  // support index
    std::vector<double> weight;
  };
  void reweight(Particles& ps, const std::vector<double>& likelihood);
  void choose_goal(const runtime::Pose& pose);

  const sim::SearchWorld& world_;
  std::string target_;
  runtime::DetectorRates detection_;
  std::vector<TargetBelief::Correlated> correlated_;
  TargetBelief model_;  // its likelihood(), not its histogram
  Rng rng_;
  CellDistances cells_apart_;
  Particles target_particles_;
  std::vector<Particles> correlated_particles_;
  std::vector<runtime::Action> plan_;
  size_t next_ = 0;
};

}  // namespace gnnav::eval
