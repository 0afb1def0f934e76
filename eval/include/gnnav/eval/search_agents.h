#pragma once
// The object-search methods the benchmark compares, as SearchAgents (search_episode.h).
//
// GnnAgent (GNN-Nav): the robot knows the stationary objects (receptacles, and objects neither
// pickupable nor moveable). The runtime's SearchSession ranks them with the trained model; the
// agent drives (A* on the grid) to a viewpoint of the best one, within 1.0 m, facing it, with
// line of sight; on arrival it feeds everything it detected on the way into the session, which
// ranks again. As soon as the target class is detected it drives to a viewpoint of the
// detection and says Done there (DoneRule). With no area left it explores at random.
//
// RandomAgent: a uniformly random action each step; Done by the same rule.
#include <memory>
#include <set>
#include <tuple>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "gnnav/common/random.h"
#include "gnnav/eval/search_episode.h"
#include "gnnav/runtime/grid_planner.h"
#include "gnnav/runtime/search_session.h"

namespace gnnav::eval {

// When an agent says Done (every method uses the same rule; see search_agents.cpp): true when
// the target is confirmed in reach, false when it is in reach but unconfirmed (look again),
// nullopt when it is not in reach.
class DoneRule {
 public:
  std::optional<bool> check(const SearchWorld& world, const Observation& obs, const std::string& target);

 private:
  std::vector<std::array<double, 2>> previous_;  // target detections of the previous step
};

// Actions from `from` to a viewpoint of the point xz: a free cell within max_m of it, facing
// it, with line of sight in the world (runtime::viewpoints, then A*); empty with false if none.
bool plan_to_view(const SearchWorld& world, const runtime::Pose& from, std::array<double, 2> xz, double max_m,
                  std::vector<runtime::Action>& actions);

// The model's category of each AI2-THOR type (-1: none), mapped once before episodes run in
// parallel (the label mapper caches and is not thread-safe).
using CategoryOf = std::unordered_map<std::string, int32_t>;

class GnnAgent : public SearchAgent {
 public:
  GnnAgent(const SearchWorld& world, const runtime::RuntimeModel& model, const CategoryOf& categories, const std::string& target,
           uint64_t seed);
  std::optional<runtime::Action> act(const Observation& observation) override;

  // The first ranking (for pictures): scene-graph object id -> THOR object index, probability.
  struct RankedArea {
    int object = -1;  // THOR object index
    double probability = 0;
  };
  const std::vector<RankedArea>& first_ranking() const { return first_ranking_; }
  const std::vector<int>& visited() const { return visited_; }  // THOR object indices, in order

 private:
  // Plans to a viewpoint of xz (within max_m, facing it, line of sight in the world); false if none.
  bool plan_to(const runtime::Pose& from, std::array<double, 2> xz, double max_m);
  std::optional<runtime::Action> follow();

  const SearchWorld& world_;
  const CategoryOf& categories_;
  std::string target_;
  runtime::GridPlanner planner_;
  std::optional<runtime::SearchSession> session_;
  std::vector<int> thor_of_;         // scene-graph object id -> THOR object index (-1: detected later)
  std::vector<runtime::Action> plan_;
  size_t next_ = 0;
  bool heading_to_area_ = false;
  std::optional<std::array<double, 2>> target_xz_;
  bool approaching_ = false;
  int looks_ = 0;
  std::vector<runtime::Detection> pending_;  // detections since the last observe()
  std::set<std::tuple<std::string, int, int>> seen_;  // (class, cell) already given to the session
  DoneRule done_rule_;
  std::vector<RankedArea> first_ranking_;
  std::vector<int> visited_;
  Rng rng_;
};

class RandomAgent : public SearchAgent {
 public:
  RandomAgent(const SearchWorld& world, const std::string& target, uint64_t seed) : world_(world), target_(target), rng_(seed) {}
  std::optional<runtime::Action> act(const Observation& observation) override;

 private:
  const SearchWorld& world_;
  std::string target_;
  DoneRule done_rule_;
  Rng rng_;
};

}  // namespace gnnav::eval
