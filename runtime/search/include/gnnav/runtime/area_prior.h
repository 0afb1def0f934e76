#pragma once
// Where the searcher expects the target: a share per area (known object), from the learned
// model (the product) or from a fixed table (the ablations and references of the evaluation).
// The searcher weighs the shares against the drive (searcher.h); only the prior differs between
// the product and its ablations, so a comparison on identical episodes isolates what it buys.
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gnnav/runtime/home_memory.h"
#include "gnnav/runtime/link_predictor.h"
#include "gnnav/runtime/room_prior.h"
#include "gnnav/runtime/runtime_model.h"
#include "gnnav/runtime/search_map.h"
#include "gnnav/runtime/search_session.h"

namespace gnnav::runtime {

class AreaPrior {
 public:
  virtual ~AreaPrior() = default;
  // The areas best first: Ranked::object is the scene id (the known objects are ids 0..K-1, in
  // the map's order; what observe() added follows, in order), Ranked::share the area's share.
  virtual const std::vector<Ranked>& rank() = 0;
  // What the robot saw since the last call (new objects only): a prior that learns from the
  // scene adds them to it (each takes the next scene id, whether it ranks it or not).
  virtual void observe(const std::vector<Detection>& detections) = 0;
};

// The learned prior: the runtime's SearchSession over the known objects. `update`: detections
// go into its scene graph and the model ranks again (the product); without, the first ranking
// stays (an ablation).
class ModelPrior : public AreaPrior {
 public:
  ModelPrior(const RuntimeModel& model, const std::vector<KnownObject>& known, int32_t target_category,
             bool update = true);
  const std::vector<Ranked>& rank() override;
  void observe(const std::vector<Detection>& detections) override;

  // In a home whose map names the rooms (KnownObject::room), weighs each area by its room:
  //     share'_a = P(room(a) | target) · share_a / Σ_{b in room(a)} share_b,
  // P(room | target) from `rooms` (room_prior.h) for `target_label`, and within a room the
  // model's shares as they are. An object found during the search belongs to the room of the
  // known object nearest to it. A map with one room (or none named) ranks as without.
  // Call it before the first observe(); `rooms` must outlive the prior.
  void use_rooms(const RoomPrior& rooms, std::string_view target_label);

 private:
  const std::vector<Ranked>& weigh_rooms(const std::vector<Ranked>& ranking);
  std::optional<SearchSession> session_;
  bool update_;
  std::vector<Ranked> first_, weighed_;
  std::vector<Eigen::Vector3f> known_at_;         // the known objects' positions
  std::vector<std::string> room_names_, labels_;  // and their rooms and labels
  std::vector<int> room_of_;                      // per scene id, an index into room_share_
  std::vector<double> room_share_;                // P(room | target); empty: rooms not used
};

// Shares given per known object and never updated (scores from a table, a random order, the
// answer): normalised, ties broken by `tie_order` (a permutation, its first best), and areas
// found later rank after every known one. Each score counts as at least `floor` times the best:
// an area a table knows nothing of is unlikely, not impossible (0: a score of 0 stays 0).
class FixedPrior : public AreaPrior {
 public:
  explicit FixedPrior(std::vector<double> scores, std::vector<int> tie_order = {}, double floor = 0.01);
  const std::vector<Ranked>& rank() override { return ranking_; }
  void observe(const std::vector<Detection>&) override {}

 private:
  std::vector<Ranked> ranking_;
};

// The scene graph of a map's known objects, ids 0..K-1 in order (what ModelPrior ranks).
SceneGraph known_scene(const std::vector<KnownObject>& known);

// The learned prior's first ranking of `receptacles` for a target, before the robot has seen
// anything: ModelPrior's, weighed by P(room | target) when `rooms` is given and the receptacles
// name more than one room. What `gnnav prior`, serve's "prior" and Python's gnnav.prior answer,
// so the ranking a user inspects is the one the searcher starts from.
std::vector<Ranked> rank_receptacles(const RuntimeModel& model, const std::vector<KnownObject>& receptacles,
                                     int32_t target_category, const RoomPrior* rooms = nullptr,
                                     std::string_view target_label = {});

}  // namespace gnnav::runtime
