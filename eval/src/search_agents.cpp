#include "gnnav/eval/search_agents.h"

#include <cmath>

#include "gnnav/common/error.h"

namespace gnnav::eval {
namespace {

runtime::Action random_action(Rng& rng) {
  switch (rng.below(3)) {
    case 0: return runtime::Action::kMoveAhead;
    case 1: return runtime::Action::kRotateLeft;
    default: return runtime::Action::kRotateRight;
  }
}

constexpr int kLooksBeforeGivingUp = 3;  // re-looks at a detection that is no longer seen
// Extra looks (each RotateLeft then RotateRight, back to the same pose) at a spot where the
// home's memory last found the target: a detector that sees a small thing in 4 frames of 10
// misses it at one look more often than not, and there the target is likeliest.
constexpr int kLooksAtARememberedSpot = 2;

}  // namespace

bool target_detected_in_reach(const SearchWorld& world, const Observation& obs, const std::string& target) {
  for (const auto& d : obs.detections)
    if (d.type == target && world.distance(obs.pose, d.xz) <= world.options().success_distance_m) return true;
  return false;
}

bool plan_to_view(const SearchWorld& world, const runtime::Pose& from, std::array<double, 2> xz, double max_m,
                  std::vector<runtime::Action>& actions) {
  runtime::ViewpointOptions vo;
  vo.max_distance_m = max_m;
  vo.require_line_of_sight = false;  // checked below against what blocks sight, not what blocks driving
  const runtime::Cell goal_cell = world.grid().world_to_cell(xz[0], xz[1]);
  std::vector<runtime::Pose> goals;
  for (const auto& v : runtime::viewpoints(world.grid(), xz, vo))
    if (world.line_of_sight(v.cell, goal_cell)) goals.push_back(v);
  actions.clear();
  if (goals.empty()) return false;
  const auto plan = runtime::GridPlanner(world.grid()).plan(from, goals);
  if (!plan.found()) return false;
  actions = plan.actions;
  return true;
}

AreaSearchAgent::AreaSearchAgent(const SearchWorld& world, const OrderingInputs& in,
                                 std::unique_ptr<AreaOrdering> ordering)
    : world_(world),
      categories_(*in.categories),
      target_(in.target),
      known_(in.known),
      ordering_(std::move(ordering)),
      rng_(in.seed) {
  for (int i : known_) {
    const runtime::Cell cell = world.cell_of(i);
    seen_.insert({world.scene().objects[static_cast<size_t>(i)].type, cell.col, cell.row});  // known already
  }
}

std::unique_ptr<AreaSearchAgent> make_area_agent(const std::string& method, OrderingInputs in) {
  if (!in.world || !in.categories) throw Error("search agent: no world or categories given");
  in.known = known_objects(in.world->scene(), in.target, *in.categories);
  auto ordering = make_ordering(method, in);
  return std::make_unique<AreaSearchAgent>(*in.world, in, std::move(ordering));
}

bool AreaSearchAgent::plan_to(const runtime::Pose& from, std::array<double, 2> xz, double max_m) {
  next_ = 0;
  return plan_to_view(world_, from, xz, max_m, plan_);
}

std::optional<runtime::Action> AreaSearchAgent::follow() {
  if (next_ < plan_.size()) return plan_[next_++];
  return std::nullopt;
}

// Remembers what was seen: the target's place, and new objects for the ordering (keyed by class
// and cell; the agent cannot tell a true detection from a false one).
void AreaSearchAgent::remember(const Observation& obs) {
  for (const auto& d : obs.detections) {
    if (d.type == target_) {
      if (!target_xz_) looks_ = 0;
      target_xz_ = d.xz;
      continue;
    }
    const runtime::Cell c = world_.grid().world_to_cell(d.xz[0], d.xz[1]);
    if (!seen_.insert({d.type, c.col, c.row}).second) continue;
    const auto cat = categories_.find(d.type);
    runtime::Detection det;
    det.label = d.type;
    det.category = cat == categories_.end() ? -1 : cat->second;
    det.position = Eigen::Vector3f(static_cast<float>(d.xz[0]), static_cast<float>(d.y), static_cast<float>(d.xz[1]));
    pending_.push_back(std::move(det));
  }
}

void AreaSearchAgent::hand_over_detections() {
  ordering_->observe(pending_);
  pending_.clear();
}

// Approaches a detected target; if it is not there on arrival after a few looks, it was a
// false detection (or is hidden from here): forget it and search on (nullopt).
std::optional<runtime::Action> AreaSearchAgent::approach_target(const Observation& obs) {
  if (!approaching_) {
    approaching_ = plan_to(obs.pose, *target_xz_, world_.options().success_distance_m);
    if (!approaching_) target_xz_.reset();
  }
  if (approaching_) {
    if (auto a = follow()) return a;
    approaching_ = false;
    if (++looks_ <= kLooksBeforeGivingUp) return runtime::Action::kRotateLeft;  // look again from here
    target_xz_.reset();
  }
  heading_to_area_ = false;
  plan_.clear();
  return std::nullopt;
}

// The next area the ordering gives that can be reached and seen.
std::optional<runtime::Action> AreaSearchAgent::next_area(const Observation& obs) {
  for (int k; (k = ordering_->next(obs.pose.cell)) >= 0;) {
    const int thor = known_[static_cast<size_t>(k)];
    if (first_ranking_.empty())
      for (const auto& a : ordering_->ranking()) {
        RankedArea r{known_[static_cast<size_t>(a.known)], a.score, {}};
        for (int b : a.because) r.because.push_back(known_[static_cast<size_t>(b)]);
        first_ranking_.push_back(std::move(r));
      }
    visited_.push_back(thor);
    const auto spot = ordering_->spot();  // where memory last saw the target there, else the object itself
    if (plan_to(obs.pose, spot ? *spot : world_.xz(thor), world_.options().success_distance_m)) {
      heading_to_area_ = true;
      at_spot_ = spot.has_value();
      if (auto a = follow()) return a;
      heading_to_area_ = false;  // already there: this view was the area's
    }
    hand_over_detections();
  }
  return std::nullopt;
}

std::optional<runtime::Action> AreaSearchAgent::act(const Observation& obs) {
  if (target_detected_in_reach(world_, obs, target_)) return std::nullopt;  // Done
  remember(obs);
  if (target_xz_)
    if (auto a = approach_target(obs)) return a;
  if (target_xz_) looking_again_ = 0;
  if (looking_again_ > 0) return look_again();
  if (heading_to_area_) {
    if (auto a = follow()) return a;
    heading_to_area_ = false;
    if (at_spot_) {
      at_spot_ = false;
      looking_again_ = 2 * kLooksAtARememberedSpot;
      return look_again();
    }
    hand_over_detections();  // arrived: what it saw on the way and here
  }
  if (auto a = next_area(obs)) return a;
  return random_action(rng_);  // no area left: explore
}

// One action of looking again from the arrival pose: turn away, then back; after the last, what
// was seen there is handed over (the next act() asks for the next area).
std::optional<runtime::Action> AreaSearchAgent::look_again() {
  --looking_again_;
  if (looking_again_ == 0) hand_over_detections();
  return looking_again_ % 2 == 1 ? runtime::Action::kRotateLeft : runtime::Action::kRotateRight;
}

std::optional<runtime::Action> RandomAgent::act(const Observation& obs) {
  if (target_detected_in_reach(world_, obs, target_)) return std::nullopt;
  return random_action(rng_);
}

ConfirmationGuard::ConfirmationGuard(const SearchWorld& world, std::unique_ptr<SearchAgent> inner, std::string target,
                                     int sightings)
    : world_(world), inner_(std::move(inner)), target_(std::move(target)), sightings_(sightings) {
  if (sightings_ < 1) throw Error("confirmation guard: at least one sighting");
}

std::optional<runtime::Action> ConfirmationGuard::act(const Observation& obs) {
  if (looking_ == 1) {  // turned away to look again: turn back, unseen by the agent
    looking_ = 0;
    return runtime::Action::kRotateRight;
  }
  std::vector<std::array<double, 2>> now;
  for (const auto& d : obs.detections)
    if (d.type == target_ && world_.distance(obs.pose, d.xz) <= world_.options().success_distance_m)
      now.push_back(d.xz);
  history_.push_back(std::move(now));
  const auto action = inner_->act(obs);
  if (action) return action;
  // Done: confirmed when some detection now has one at nearly its place in each earlier view.
  constexpr double kSamePlace_m = 0.5;
  const size_t n = history_.size(), need = static_cast<size_t>(sightings_);
  bool confirmed = false;
  if (n >= need)
    for (const auto& p : history_.back()) {
      bool all = true;
      for (size_t k = n - need; k + 1 < n && all; ++k) {
        bool near = false;
        for (const auto& q : history_[k]) near = near || std::hypot(p[0] - q[0], p[1] - q[1]) <= kSamePlace_m;
        all = near;
      }
      confirmed = confirmed || all;
    }
  if (confirmed) return std::nullopt;
  looking_ = 1;
  return runtime::Action::kRotateLeft;
}

}  // namespace gnnav::eval
