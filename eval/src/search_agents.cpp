#include "gnnav/eval/search_agents.h"

#include <cmath>
#include <set>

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

}  // namespace

// Done when the target class is detected within the success distance and was also detected,
// at nearly the same place, in the previous observation: one detection may be a false positive
// (the detector's rate for a class is up to 0.3 per step), two in a row at one place rarely are.
// An unconfirmed sighting in reach asks for a second look (a rotation, undone by replanning).
std::optional<bool> DoneRule::check(const SearchWorld& world, const Observation& obs, const std::string& target) {
  constexpr double kSamePlace_m = 0.5;
  std::vector<std::array<double, 2>> now;
  bool in_reach = false, confirmed = false;
  for (const auto& d : obs.detections) {
    if (d.type != target) continue;
    now.push_back(d.xz);
    if (world.distance(obs.pose, d.xz) > world.options().success_distance_m) continue;
    in_reach = true;
    for (const auto& p : previous_)
      if (std::hypot(p[0] - d.xz[0], p[1] - d.xz[1]) <= kSamePlace_m) confirmed = true;
  }
  previous_ = std::move(now);
  if (confirmed) return true;
  if (in_reach) return false;
  return std::nullopt;
}

namespace {

constexpr int kLooksBeforeGivingUp = 3;  // re-looks at a detection that is no longer seen

}  // namespace

GnnAgent::GnnAgent(const SearchWorld& world, const runtime::RuntimeModel& model, const CategoryOf& categories,
                   const std::string& target, uint64_t seed)
    : world_(world), categories_(categories), target_(target), planner_(world.grid()), rng_(seed) {
  const auto t = categories_.find(target);
  if (t == categories_.end() || t->second < 0) throw Error("GNN-Nav agent: the target " + target + " does not map onto the model");
  const auto& objects = world.scene().objects;
  runtime::SceneGraph known;
  std::vector<int> known_id(objects.size(), -1);
  for (size_t i = 0; i < objects.size(); ++i) {
    const auto& o = objects[i];
    if (!o.stationary() || o.type == "Floor") continue;
    runtime::SceneObject so;
    so.label = o.type;
    const auto c = categories_.find(o.type);
    so.category = c == categories_.end() ? -1 : c->second;
    so.position = o.position;
    so.stationary = true;
    so.parent = o.parent >= 0 ? known_id[static_cast<size_t>(o.parent)] : -1;
    known_id[i] = known.add(so);
    thor_of_.push_back(static_cast<int>(i));
    const runtime::Cell cell = world.cell_of(static_cast<int>(i));
    seen_.insert({o.type, cell.col, cell.row});  // known already
  }
  session_.emplace(model, std::move(known), t->second, runtime::SearchOptions{1 << 30, 0});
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

bool GnnAgent::plan_to(const runtime::Pose& from, std::array<double, 2> xz, double max_m) {
  next_ = 0;
  return plan_to_view(world_, from, xz, max_m, plan_);
}

std::optional<runtime::Action> GnnAgent::follow() {
  if (next_ < plan_.size()) return plan_[next_++];
  return std::nullopt;
}

std::optional<runtime::Action> GnnAgent::act(const Observation& obs) {
  if (const auto done = done_rule_.check(world_, obs, target_)) {
    if (*done) return std::nullopt;  // Done
    return runtime::Action::kRotateLeft;  // look again
  }
  // Remember what was seen: the target's place, and new objects for the scene graph (keyed by
  // class and cell; the agent cannot tell a true detection from a false one).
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

  // Approach a detected target; if it is not there on arrival after a few looks, it was a
  // false detection (or is hidden from here): forget it and search on.
  if (target_xz_) {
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
  }

  if (heading_to_area_) {
    if (auto a = follow()) return a;
    heading_to_area_ = false;
    session_->observe(pending_);  // arrived: what it saw on the way and here
    for (size_t i = 0; i < pending_.size(); ++i) thor_of_.push_back(-1);
    pending_.clear();
  }
  // The next area the model ranks best that can be reached and seen.
  for (int tries = 0; tries < 1000; ++tries) {
    const auto area = session_->next_area();
    if (!area) break;
    const int thor = thor_of_[static_cast<size_t>(area->object)];
    if (first_ranking_.empty())
      for (const auto& r : session_->ranking()) first_ranking_.push_back({thor_of_[static_cast<size_t>(r.object)], r.probability});
    if (thor >= 0) visited_.push_back(thor);
    const auto& pos = session_->scene().object(area->object).position;
    if (plan_to(obs.pose, {pos.x(), pos.z()}, world_.options().success_distance_m)) {
      heading_to_area_ = true;
      if (auto a = follow()) return a;
      heading_to_area_ = false;  // already there: this view was the area's
    }
    session_->observe(pending_);
    for (size_t i = 0; i < pending_.size(); ++i) thor_of_.push_back(-1);
    pending_.clear();
  }
  return random_action(rng_);  // no area left: explore
}

std::optional<runtime::Action> RandomAgent::act(const Observation& obs) {
  if (const auto done = done_rule_.check(world_, obs, target_)) {
    if (*done) return std::nullopt;
    return runtime::Action::kRotateLeft;
  }
  return random_action(rng_);
}

}  // namespace gnnav::eval
