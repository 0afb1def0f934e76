#include "gnnav/runtime/search_session.h"

#include <algorithm>
#include <cmath>

#include "gnnav/common/error.h"

namespace gnnav::runtime {

void SearchOptions::validate() const {
  if (max_steps < 1) throw Error("search options: max_steps must be at least 1, not " + std::to_string(max_steps));
  if (max_areas < 0) throw Error("search options: max_areas must not be negative (0: every candidate)");
  if (!(look_cost > 0) || !std::isfinite(look_cost)) throw Error("search options: look_cost must be a positive number");
}

SearchSession::SearchSession(const RuntimeModel& model, SceneGraph scene, int32_t target, SearchOptions options)
    : predictor_(model), scene_(std::move(scene)), target_(target), options_(options) {
  if (target < 0 || target >= static_cast<int32_t>(model.vocabulary().size()))
    throw Error("search session: the target is not a category of the model");
  options_.validate();
  searched_.assign(static_cast<size_t>(scene_.size()), false);
  reserve_ahead();
  predictor_.keep_known(scene_);
}

void SearchSession::restart(SceneGraph scene, int32_t target) {
  if (target < 0 || target >= static_cast<int32_t>(predictor_.model().vocabulary().size()))
    throw Error("search session: the target is not a category of the model");
  scene_ = std::move(scene);
  target_ = target;
  searched_.assign(static_cast<size_t>(scene_.size()), false);
  visited_.clear();
  ranking_.clear();
  found_ = false;
  stale_ = true;
  steps_ = 0;
  memory_ = nullptr;
  recorder_.reset();
  reserve_ahead();
  predictor_.keep_known(scene_);
}

void SearchSession::use_memory(const HomeMemory& memory, std::string target_label, double day) {
  memory_ = &memory;
  recorder_.emplace(&memory, std::move(target_label), day);
  memory_day_ = day;
  stale_ = true;
}

std::vector<MemoryRecord> SearchSession::memory_records() const {
  return recorder_ ? recorder_->records() : std::vector<MemoryRecord>{};
}

// The prior's shares become the memory's posterior belief, and the ranking follows it (ties
// keep the prior's order).
void SearchSession::apply_memory() {
  places_.clear();
  shares_.clear();
  for (const Ranked& r : ranking_) places_.push_back(place_key(scene_.object(r.object))), shares_.push_back(r.share);
  const std::vector<double> belief = memory_->belief(recorder_->target(), places_, shares_, memory_day_);
  for (size_t i = 0; i < ranking_.size(); ++i) {
    ranking_[i].share = belief[i];
    ranking_[i].remembered = memory_->last_position(recorder_->target(), places_[i]);
  }
  std::stable_sort(ranking_.begin(), ranking_.end(),
                   [](const Ranked& a, const Ranked& b) { return a.share > b.share; });
}

void SearchSession::reserve_ahead() {
  // Room for a long search's detections, so observe() does not reallocate.
  const int room = scene_.size() + 256;
  scene_.reserve(room, static_cast<int>(scene_.edges().size()) + 16 * 256);
  searched_.reserve(static_cast<size_t>(room));
  candidates_.reserve(static_cast<size_t>(room));
  ranking_.reserve(static_cast<size_t>(room));
  visited_.reserve(static_cast<size_t>(room));
}

bool SearchSession::done() const {
  if (found_ || steps_ >= options_.max_steps) return true;
  if (options_.max_areas > 0 && static_cast<int>(visited_.size()) >= options_.max_areas) return true;
  return false;
}

void SearchSession::predict() {
  candidates_.clear();
  for (int id = 0; id < scene_.size(); ++id)
    if (scene_.object(id).stationary && !searched_[static_cast<size_t>(id)]) candidates_.push_back(id);
  predictor_.rank(scene_, target_, candidates_, ranking_);
  if (memory_) apply_memory();
  stale_ = false;
}

const std::vector<Ranked>& SearchSession::rank_candidates() {
  if (stale_) predict();
  return ranking_;
}

std::optional<Ranked> SearchSession::next_area() {
  if (done()) return std::nullopt;
  if (stale_) predict();
  for (const Ranked& r : ranking_) {
    if (searched_[static_cast<size_t>(r.object)]) continue;
    searched_[static_cast<size_t>(r.object)] = true;
    visited_.push_back(r.object);
    return r;
  }
  return std::nullopt;
}

std::optional<Ranked> SearchSession::next_area(const std::vector<double>& cost) {
  if (done()) return std::nullopt;
  if (stale_) predict();
  double mean = 0;
  for (double c : cost) mean += c;
  mean = cost.empty() ? 0.0 : mean / static_cast<double>(cost.size());
  const Ranked* best = nullptr;
  double best_value = -1;
  for (const Ranked& r : ranking_) {
    if (searched_[static_cast<size_t>(r.object)]) continue;
    const double c = static_cast<size_t>(r.object) < cost.size() ? cost[static_cast<size_t>(r.object)] : mean;
    const double value = r.share / (std::max(0.0, c) + options_.look_cost);
    if (value > best_value) best_value = value, best = &r;  // ties: the higher-ranked one
  }
  if (best == nullptr) return std::nullopt;
  searched_[static_cast<size_t>(best->object)] = true;
  visited_.push_back(best->object);
  return *best;
}

bool SearchSession::observe(const std::vector<Detection>& detections) {
  if (recorder_) {
    if (!visited_.empty()) recorder_->looked_at(scene_, visited_.back());
    for (const Detection& d : detections)
      if (!d.stationary) recorder_->seen(scene_, d.label, d.position, d.parent);
  }
  for (const Detection& d : detections) {
    if (d.category == target_) found_ = true;
    SceneObject o;
    o.label = d.label;
    o.category = d.category;
    o.position = d.position;
    o.stationary = d.stationary;
    o.parent = d.parent;
    scene_.add(std::move(o));
    searched_.push_back(false);
  }
  stale_ = true;
  return found_;
}

}  // namespace gnnav::runtime
