#pragma once
// The object-search methods the benchmark compares, as SearchAgents (search_episode.h).
//
// AreaSearchAgent (GNN-Nav, and its ablations): the robot knows the home's furniture and
// fixtures (known_map.h). An AreaOrdering (area_ordering.h) says which one to search next; the
// agent drives (A* on the grid) to a viewpoint of it, within 1.0 m, facing it, with line of
// sight; on arrival it gives everything it detected on the way to the ordering, and asks for
// the next. When it detects the target class it drives to a viewpoint of the detection and says
// Done as soon as a detection of the target is within the success distance. A detection that is
// not there on arrival, after a few looks, is dropped. With no area left it explores at random.
//
// RandomAgent: a uniformly random action each step; Done when a detection of the target is
// within the success distance.
//
// ConfirmationGuard: wraps any agent. The benchmark offers it to every method or to none.
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "gnnav/common/random.h"
#include "gnnav/eval/area_ordering.h"
#include "gnnav/eval/known_map.h"
#include "gnnav/eval/search_episode.h"
#include "gnnav/runtime/grid_planner.h"
#include "gnnav/runtime/search_session.h"

namespace gnnav::eval {

// Whether a detection of `target` in the observation is within the success distance.
bool target_detected_in_reach(const SearchWorld& world, const Observation& obs, const std::string& target);

// Actions from `from` to a viewpoint of the point xz: a free cell within max_m of it, facing
// it, with line of sight in the world (runtime::viewpoints, then A*); empty with false if none.
bool plan_to_view(const SearchWorld& world, const runtime::Pose& from, std::array<double, 2> xz, double max_m,
                  std::vector<runtime::Action>& actions);

class AreaSearchAgent : public SearchAgent {
 public:
  // `inputs.known` are the objects the robot knows; `ordering` orders them (make_ordering).
  AreaSearchAgent(const SearchWorld& world, const OrderingInputs& inputs, std::unique_ptr<AreaOrdering> ordering);
  std::optional<runtime::Action> act(const Observation& observation) override;

  // The first ranking (for pictures and explanations): THOR object indices, best first.
  struct RankedArea {
    int object = -1;
    double probability = 0;
    std::vector<int> because;  // the known objects the model's attention weighed most
  };
  const std::vector<RankedArea>& first_ranking() const { return first_ranking_; }
  const std::vector<int>& visited() const { return visited_; }  // THOR object indices, in order
  const std::vector<int>& known() const { return known_; }      // THOR object indices

 private:
  bool plan_to(const runtime::Pose& from, std::array<double, 2> xz, double max_m);
  std::optional<runtime::Action> follow();
  void remember(const Observation& obs);
  std::optional<runtime::Action> approach_target(const Observation& obs);
  std::optional<runtime::Action> next_area(const Observation& obs);
  void hand_over_detections();
  std::optional<runtime::Action> look_again();

  const SearchWorld& world_;
  const CategoryOf& categories_;
  std::string target_;
  std::vector<int> known_;
  std::unique_ptr<AreaOrdering> ordering_;
  std::vector<runtime::Action> plan_;
  size_t next_ = 0;
  bool heading_to_area_ = false;
  bool at_spot_ = false;   // the area being driven to is a spot the home's memory remembers
  int looking_again_ = 0;  // actions left of looking again there
  std::optional<std::array<double, 2>> target_xz_;
  bool approaching_ = false;
  int looks_ = 0;
  std::vector<runtime::Detection> pending_;           // detections since the last hand-over
  std::set<std::tuple<std::string, int, int>> seen_;  // (class, cell) already handed over
  std::vector<RankedArea> first_ranking_;
  std::vector<int> visited_;
  Rng rng_;
};

// The GNN-Nav agent with the ordering `method` (area_orderings()) on the scene's known map.
std::unique_ptr<AreaSearchAgent> make_area_agent(const std::string& method, OrderingInputs inputs);

class RandomAgent : public SearchAgent {
 public:
  RandomAgent(const SearchWorld& world, const std::string& target, uint64_t seed)
      : world_(world), target_(target), rng_(seed) {}
  std::optional<runtime::Action> act(const Observation& observation) override;

 private:
  const SearchWorld& world_;
  std::string target_;
  Rng rng_;
};

// A confirmation guard around any agent: its Done is let through only when the target was
// detected within the success distance, at nearly one place (0.5 m), in each of the last
// `sightings` observations the agent acted on. Otherwise the guard looks again (RotateLeft, then
// RotateRight back to the same pose, two actions the agent does not see) and the agent acts on
// the view it returns to. The same guard, with the same count, wraps every method or none.
class ConfirmationGuard : public SearchAgent {
 public:
  ConfirmationGuard(const SearchWorld& world, std::unique_ptr<SearchAgent> inner, std::string target, int sightings);
  std::optional<runtime::Action> act(const Observation& observation) override;
  SearchAgent& inner() { return *inner_; }

 private:
  const SearchWorld& world_;
  std::unique_ptr<SearchAgent> inner_;
  std::string target_;
  int sightings_;
  std::vector<std::vector<std::array<double, 2>>> history_;  // target detections in reach, per observation acted on
  int looking_ = 0;                                          // 1: turned away, 0: not looking again
};

}  // namespace gnnav::eval
