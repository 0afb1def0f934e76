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

}  // namespace

bool target_detected_in_reach(const sim::SearchWorld& world, const sim::Observation& obs, const std::string& target) {
  for (const auto& d : obs.detections)
    if (d.type == target && world.distance(obs.pose, d.xz) <= world.options().success_distance_m) return true;
  return false;
}

bool plan_to_view(const sim::SearchWorld& world, const runtime::Pose& from, std::array<double, 2> xz, double max_m,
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

SearcherAgent::SearcherAgent(const sim::CategoryOf& categories, std::vector<int> known,
                             std::unique_ptr<runtime::Searcher> searcher)
    : categories_(categories), known_(std::move(known)), searcher_(std::move(searcher)) {}

int SearcherAgent::thor_object(int area) const {
  return area >= 0 && static_cast<size_t>(area) < known_.size() ? known_[static_cast<size_t>(area)] : -1;
}

std::optional<runtime::Action> SearcherAgent::act(const sim::Observation& obs) {
  std::vector<runtime::Detection> detections;
  for (const sim::SeenObject& s : obs.detections) {
    runtime::Detection d;
    d.label = s.type;
    const auto c = categories_.find(s.type);
    d.category = c == categories_.end() ? -1 : c->second;
    d.position = Eigen::Vector3f(static_cast<float>(s.xz[0]), static_cast<float>(s.y), static_cast<float>(s.xz[1]));
    detections.push_back(std::move(d));
  }
  const runtime::SearchDecision decision = searcher_->step(obs.pose, detections);
  if (tracing_) trace_.push_back({obs.pose, obs.detections, decision});
  if (decision.phase == runtime::SearchPhase::kFound) return std::nullopt;  // Done
  // Out of steps: the simulator ends the episode on this action whatever it is.
  return decision.action.value_or(runtime::Action::kRotateLeft);
}

std::unique_ptr<SearcherAgent> make_searcher_agent(const std::string& method, PriorInputs in,
                                                   const runtime::SearcherOptions& options,
                                                   const runtime::DetectorRates& rates,
                                                   std::shared_ptr<const runtime::SearchMap> map) {
  if (!in.world || !in.categories) throw Error("search agent: no world or categories given");
  in.known = sim::known_objects(in.world->scene(), in.target, *in.categories);
  if (!map) map = sim::make_search_map(*in.world, in.known, *in.categories, rates, options.map);
  const auto t = in.categories->find(in.target);
  auto searcher =
      std::make_unique<runtime::Searcher>(map, make_area_prior(method, in), t == in.categories->end() ? -1 : t->second,
                                          in.target, searcher_options_for(method, options));
  if (in.memory) searcher->use_memory(*in.memory, in.target, in.memory_day);
  return std::make_unique<SearcherAgent>(*in.categories, in.known, std::move(searcher));
}

std::optional<runtime::Action> RandomAgent::act(const sim::Observation& obs) {
  if (target_detected_in_reach(world_, obs, target_)) return std::nullopt;
  return random_action(rng_);
}

ConfirmationGuard::ConfirmationGuard(const sim::SearchWorld& world, std::unique_ptr<sim::SearchAgent> inner,
                                     std::string target, int sightings)
    : world_(world), inner_(std::move(inner)), target_(std::move(target)), sightings_(sightings) {
  if (sightings_ < 1) throw Error("confirmation guard: at least one sighting");
}

std::optional<runtime::Action> ConfirmationGuard::act(const sim::Observation& obs) {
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
