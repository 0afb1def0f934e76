#pragma once
// One object-search episode in the simulator: a floorplan, a target class, a start pose and a
// seed. Every method runs the same episodes. Each step the agent sees what the detector reports
// from its pose and answers with an action (MoveAhead, RotateLeft, RotateRight) or Done.
//
// Scoring, one rule for every method. Success: Done while an instance of the target type is
// within the success distance (1.0 m) of the robot, inside its 90-degree field of view and in
// line of sight (SearchWorld::success_at: ground truth, as COS-POMDP's published success(), not
// the detector's draw for that step). Each method decides when to say Done by its own policy.
// The budget counts every action, Done included. SPL = success * shortest / max(path, shortest), in metres moved; the
// shortest path runs from the start to the nearest free cell within 1.0 m of a visible target
// instance with line of sight to it (SearchWorld::shortest_path_m).
#include <cstdint>
#include <memory>
#include <optional>
#include <random>
#include <string>
#include <vector>

#include "gnnav/common/random.h"
#include "gnnav/runtime/detector_profile.h"
#include "gnnav/sim/search_world.h"

namespace gnnav::sim {

struct SeenObject {
  std::string type;
  std::array<double, 2> xz{};  // where the detector puts it (the true centre for a true detection)
  double y = 0.9;              // its height (metres; a false positive's is a table's)
  int object = -1;             // scene object index; -1 for a false positive (agents must not read it)
};

struct Observation {
  runtime::Pose pose;
  std::vector<SeenObject> detections;
  int step = 0;        // actions taken so far
  int steps_left = 0;  // actions the budget still allows
};

// The detector: per class, a true-positive rate and a range (runtime::DetectorProfile), and false
// positives of the classes in `false_positive_classes`, each placed at a uniformly random point of
// the view's sector (within the class range). The rates are those of the room type an object
// stands in, and a false positive's those of the room the robot is in. `ideal`: every object in view within its class
// range is detected, with no false positives.
class DetectorSimulator {
 public:
  DetectorSimulator(const SearchWorld& world, const runtime::DetectorProfile& params, bool ideal,
                    std::vector<std::string> false_positive_classes = {});
  // Ideal detection with one range for every class (metres) instead of each class's own.
  void set_ideal_range(double range_m) { ideal_range_m_ = range_m; }
  std::vector<SeenObject> observe(const runtime::Pose& pose, Rng& rng) const;
  // Of a type in a room type (in a home each object's rates are those of the room it stands in):
  // the class's range, how far a detection of it can reach at all, and the rates the detector
  // draws it with (an ideal detector: all in range, nothing beyond).
  double range_of(const std::string& type, const std::string& room_type) const;
  double reach_of(const std::string& type, const std::string& room_type) const;
  runtime::DetectorRates rates_of(const std::string& type, const std::string& room_type) const;

 private:
  const SearchWorld& world_;
  const runtime::DetectorProfile& params_;
  bool ideal_;
  double ideal_range_m_ = 0;
  std::vector<std::string> fp_classes_;
};

// The rates of a class as a method is told them: the profile's, or with ideal detection 0.99 and
// 0.001 within the class's range and nothing beyond (what the searcher and the POMDPs get). In a
// home (room type "home") the profile's rows for the class in the first room type that has them
// (kitchen, living room, bedroom, bathroom), as a detector's spec sheet would give one figure.
runtime::DetectorRates told_rates(const runtime::DetectorProfile& profile, const std::string& room_type,
                                  const std::string& cls, bool ideal);

class SearchAgent {
 public:
  virtual ~SearchAgent() = default;
  // The next action, or nullopt for Done.
  virtual std::optional<runtime::Action> act(const Observation& observation) = 0;
};

struct Episode {
  int world = -1;  // index into the benchmark's worlds
  std::string scene, room_type, target;
  runtime::Pose start;
  uint64_t seed = 0;
  double shortest_m = 0;  // the shortest path to success
};

struct EpisodeResult {
  bool success = false, done = false;  // done: the agent said Done (success or not)
  int steps = 0;
  double path_m = 0, spl = 0;
  std::vector<runtime::Cell> path;  // cells visited, start first
  runtime::Pose final_pose;         // where the robot ended
  int first_in_view = -1;           // the first step a target instance was in the detector's view within its reach
  int first_detected = -1;          // the first step the detector truly reported one (not a false positive)
};

// An episode with a start pose drawn from `seed`: a free cell and a heading from which a target
// instance can be reached (SearchWorld::shortest_path_m); nullopt if 20 draws find none. With
// require_reachable false, a target no start can reach (every instance in a closed container)
// still gets an episode, with shortest_m = 0: it cannot succeed, and says so.
std::optional<Episode> draw_episode(const SearchWorld& world, int world_index, const std::string& target, uint64_t seed,
                                    bool require_reachable = true);

EpisodeResult run_episode(const SearchWorld& world, const Episode& episode, SearchAgent& agent,
                          const DetectorSimulator& detector, int max_steps);

}  // namespace gnnav::sim
