#pragma once
// The searcher the robot runs: from a prior over the known furniture, the robot's map, its pose
// and what its detector reports, the next primitive action and the goal it leads to, until it
// is sure it sees the target ("found": say Done) or the budget is spent. The simulator's
// evaluation (eval/), `gnnav search`, `gnnav serve`, the Python module and the ROS node all
// drive this one class; each calls step() with every frame.
//
// Where the target may be. Each area (search_map.h) has points where the target may lie, each
// with the chance m that it is there and has not been seen yet, 1 at the start. Every frame, a
// point in view within the detector's reach at distance d is missed with the chance 1 - p(d)
// (detector_profile.h), so m ← m · (1 - p(d)): an area looked at once with a detector that sees
// 4 objects in 10 is far from cleared, and the robot may come back to it.
//
// The next look. Over every area a and each of its viewpoints v (search_map.h) the searcher
// takes the one with the largest expected find per action,
//     value(a, v) = s_a^α · Σ_{i seen from v} m_i p_i / N_a  /  (drive(v) + look_cost),
// s_a the prior's share of the area, α = prior_weight, N_a its number of points, drive(v) the
// actions to get to v (moves on the grid, and the turns) and look_cost what a look costs beyond
// them. With a prior that says nothing (equal shares, or α = 0) this is the nearest area that is
// still unseen: the prior can only reorder areas when it tells them apart. The robot drives (A*)
// to the chosen viewpoint and chooses again there, or as soon as that area has been seen on the
// way (its gain from v halved).
//
// Sure before found (sighting_tracker.h). A detection of the target makes a sighting; the
// robot goes to a pose within the success distance that has the place in view and looks at it
// (turning the way that keeps it in view) until P(target there) reaches confirm_probability, or
// the misses drop it and the search goes on. Done only at a pose that has the place in view
// within the success distance, with that certainty; on the last action of the budget, at 1/2.
//
// Step counting. The budget counts primitive actions; the searcher counts them from the pose
// changes between frames (a move is one cell, a turn 45 degrees), so a simulator that calls
// step() once per action and a robot that calls it per camera frame count alike.
#include <memory>
#include <optional>
#include <set>
#include <string>
#include <tuple>
#include <vector>

#include "gnnav/runtime/area_prior.h"
#include "gnnav/runtime/grid_planner.h"
#include "gnnav/runtime/home_memory.h"
#include "gnnav/runtime/search_map.h"
#include "gnnav/runtime/search_session.h"
#include "gnnav/runtime/sighting_tracker.h"

namespace gnnav::runtime {

// Every knob of the searcher, with the defaults chosen on floorplans 1-20 (docs/eval.md,
// "Choosing the searcher's settings"): a look costs 2 actions, and the shares count as s^0.05,
// a tempered prior: the model's support head is over-confident where it is wrong (bedrooms),
// and at α ≥ 0.1 it cost SPL there against driving to the nearest; at 0.05 it reorders areas
// whose drives are about equal, and is within noise of or above every prior-free order.
struct SearcherOptions {
  int max_steps = SearchOptions{}.max_steps;  // the budget in primitive actions, Done included (the core's default)
  double look_cost = 2.0;                     // actions a look at an area costs beyond the drive there
  double prior_weight = 0.05;                 // α: how much the prior's shares count against the drive (0: not at all)
  double surface_weight = 0;          // β: an area's share also grows as (its points)^β (1: per unit of surface)
  bool weigh_drive = true;            // false: the next area by share alone, whatever the drive (an ablation)
  double success_distance_m = 1.0;    // Done needs the target in view at most this far
  double confirm_probability = 0.99;  // P(target at the sighting) before Done
  double final_probability = 0.5;     // the same on the budget's last action
  double same_place_m = 0.5;          // detections this close are one sighting
  // With a home's memory (use_memory): a find goes into the memory once the target was seen at
  // one spot in this many frames (MemoryRecorder), so one false detection is not remembered.
  int memory_sightings = 2;
  SearchMapOptions map;  // the camera and the areas' viewpoints
  // Throws gnnav::Error naming the first option out of its range.
  void validate() const;
};

enum class SearchPhase : uint8_t {
  kSearching,    // driving to, or looking from, an area's viewpoint
  kApproaching,  // driving to a pose that sees a sighting of the target within reach
  kVerifying,    // looking at a sighting until it is sure, or drops it
  kFound,        // sure: say Done
  kOutOfSteps,   // the budget is spent
};
const char* phase_name(SearchPhase phase);  // "searching", "approaching", ...

struct SearchDecision {
  SearchPhase phase = SearchPhase::kSearching;
  std::optional<Action> action;  // the next primitive action; none when found or out of steps
  Pose goal;                     // where the actions lead (the current pose while looking)
  Pose next;                     // the pose the action leads to (the current pose without one)
  int area = -1;                 // the area searched (scene id), -1 while pursuing a sighting
  double confidence = 0;         // P(target at the best sighting), 0 without one
};

class Searcher {
 public:
  // `map` and `prior` describe the same known objects, in the same order. The target is the
  // model category (detections of it are sightings) and its label (a detection whose category
  // is -1 and whose label is this one is a sighting too). Throws gnnav::Error for bad options.
  Searcher(std::shared_ptr<const SearchMap> map, std::unique_ptr<AreaPrior> prior, int32_t target_category,
           std::string target_label, SearcherOptions options = {});

  // One frame: the robot's pose and what the detector reports there (positions in the world
  // frame). Returns what to do next.
  SearchDecision step(const Pose& pose, const std::vector<Detection>& detections);

  // Weighs the areas by the home's memory too (the memory's posterior, with the tempered prior
  // shares as its prior: home_memory.h), and records what this search sees for it. `memory`
  // must outlive the searcher. A memory with no find of the target on any area (misses only)
  // leaves the shares as they are. A find is recorded once seen at one spot in
  // SearcherOptions::memory_sightings frames (MemoryRecorder).
  void use_memory(const HomeMemory& memory, std::string label, double day);
  std::vector<MemoryRecord> memory_records() const;

  const SearchMap& map() const { return *map_; }
  const SearcherOptions& options() const { return options_; }
  const std::vector<Ranked>& ranking() const { return ranking_; }  // the prior's latest, best first
  const std::vector<Ranked>& first_ranking() const { return first_ranking_; }
  const std::vector<int>& visited() const { return visited_; }  // the areas chosen, in order (scene ids)
  const SightingTracker& sightings() const { return tracker_; }
  int steps() const { return steps_; }
  bool found() const { return found_; }
  // The chance that the target is on the area and not yet seen there (its points' mean m).
  double unseen(int area) const;

 private:
  struct Plan {
    std::vector<Action> actions;
    std::vector<Pose> states;
    size_t next = 0;
  };
  static Pose after(const Pose& pose, std::optional<Action> action);
  void count_actions(const Pose& pose);
  void take_in(const Pose& pose, const std::vector<Detection>& detections);
  void look_at_areas(const Pose& pose);
  void hand_over();
  SearchDecision decide(const Pose& pose);
  SearchDecision pursue(const Pose& pose, const Sighting& sighting);
  SearchDecision search(const Pose& pose);
  bool choose_area(const Pose& pose);
  std::vector<double> weighed_shares() const;
  const SearchArea& area(int a) const;
  int areas() const { return static_cast<int>(unseen_.size()); }
  double gain(int area, const AreaViewpoint& v) const;
  void record_memory(const Pose& pose, const std::vector<Detection>& detections);
  std::vector<int> drive_moves(Cell from) const;
  bool plan_to(const Pose& from, const std::vector<Pose>& goals);
  std::optional<Action> follow(const Pose& pose);
  Action look_action(const Pose& pose, const std::array<double, 2>* keep_in_view);
  const Sighting* best_sighting() const;
  bool can_claim(const Pose& pose, const std::array<double, 2>& xz) const;
  SearchDecision decision(SearchPhase phase, std::optional<Action> action, int area) const;

  std::shared_ptr<const SearchMap> map_;
  std::unique_ptr<AreaPrior> prior_;
  int32_t target_;
  std::string target_label_;
  SearcherOptions options_;
  GridPlanner planner_;
  SightingTracker tracker_;

  std::vector<SearchArea> found_areas_;               // stationary objects detected during the search
  std::vector<int> area_scene_id_;                    // per area (known, then found), its id in the prior's scene
  std::vector<std::vector<double>> unseen_;           // per area and point: m
  std::vector<Detection> pending_;                    // new objects since the last hand-over
  std::set<std::tuple<std::string, int, int>> seen_;  // (label, cell) already handed over
  int next_scene_id_ = 0;
  std::vector<Ranked> ranking_, first_ranking_;
  std::vector<double> share_;  // per area, from the latest ranking

  std::optional<Pose> last_pose_;
  int steps_ = 0;
  bool found_ = false;
  Plan plan_;
  Pose goal_;
  int area_ = -1;           // the area being searched (-1: none chosen)
  int viewpoint_ = -1;      // the chosen viewpoint of it
  double chosen_gain_ = 0;  // its gain when chosen
  bool pursuing_ = false;
  std::array<double, 2> pursued_xz_{};
  std::vector<std::array<double, 2>> unreachable_;  // sightings no pose in reach can see
  bool last_look_left_ = false;
  std::vector<int> visited_;

  const HomeMemory* memory_ = nullptr;
  std::string memory_label_;
  double memory_day_ = 0;
  std::optional<MemoryRecorder> recorder_;
  SceneGraph places_;  // the known objects, for the memory's place names
};

}  // namespace gnnav::runtime
