#include "gnnav/runtime/home_memory.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <limits>

#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"

namespace gnnav::runtime {

void HomeMemoryOptions::validate() const {
  if (!(prior_strength > 0) || !std::isfinite(prior_strength))
    throw Error("home memory: prior_strength must be a positive number");
  if (!(half_life_days > 0)) throw Error("home memory: half_life_days must be positive");
  if (!(miss_weight >= 0 && miss_weight <= 1)) throw Error("home memory: miss_weight must be in [0, 1]");
}

std::string place_key(const SceneObject& o) {
  if (!o.key.empty()) return o.key;
  char buf[64];
  std::snprintf(buf, sizeof buf, "@%.1f,%.1f", static_cast<double>(o.position.x()),
                static_cast<double>(o.position.z()));
  return o.label + buf;
}

uint64_t home_fingerprint(const SceneGraph& home) {
  std::vector<std::string> keys;
  for (int id = 0; id < home.size(); ++id)
    if (home.object(id).stationary) keys.push_back(place_key(home.object(id)));
  std::sort(keys.begin(), keys.end());
  uint64_t h = fnv1a64("gnnav home");
  for (const auto& k : keys) h = fnv1a64(k, fnv1a64("\n", h));
  return h;
}

namespace {

// How far a point is from an object as a place things rest at (header of attribute_place).
double place_distance(const SceneObject& o, const Eigen::Vector3f& p) {
  constexpr double kAbove_m = 0.4, kBelow_m = 0.05;
  constexpr double kUnboxedHalfSize_m = 0.5;  // without a box: its centre, less a typical half-size of furniture
  if (!o.box) return std::max(0.0, static_cast<double>((p - o.position).norm()) - kUnboxedHalfSize_m);
  const Box3& b = *o.box;
  const auto gap = [](double v, double lo, double hi) { return v < lo ? lo - v : (v > hi ? v - hi : 0.0); };
  const double dx = gap(p.x(), b.min.x(), b.max.x()), dz = gap(p.z(), b.min.z(), b.max.z());
  const double dy = gap(p.y(), b.min.y() - kBelow_m, b.max.y() + kAbove_m);
  return std::sqrt(dx * dx + dy * dy + dz * dz);
}

double footprint(const SceneObject& o) {
  if (!o.box) return 0;
  return static_cast<double>((o.box->max.x() - o.box->min.x()) * (o.box->max.z() - o.box->min.z()));
}

}  // namespace

int attribute_place(const SceneGraph& scene, const Eigen::Vector3f& position, int parent, double max_m) {
  if (parent >= 0 && parent < scene.size() && scene.object(parent).stationary) return parent;
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity(), best_area = 0;
  for (int id = 0; id < scene.size(); ++id) {
    const SceneObject& o = scene.object(id);
    if (!o.stationary) continue;
    const double d = place_distance(o, position), area = footprint(o);
    if (d < best_d - 1e-9 || (std::abs(d - best_d) <= 1e-9 && area < best_area))
      best = id, best_d = d, best_area = area;
  }
  return best_d <= max_m ? best : -1;
}

HomeMemory::HomeMemory(uint64_t fingerprint, HomeMemoryOptions options) : fingerprint_(fingerprint), options_(options) {
  options_.validate();
}

void HomeMemory::set_options(const HomeMemoryOptions& options) {
  options.validate();
  options_ = options;
}

std::string HomeMemory::day_key(const MemoryRecord& r) {
  char day[sizeof(double)];
  std::memcpy(day, &r.day, sizeof day);
  std::string k;
  k.reserve(r.label.size() + r.place.size() + 2 + sizeof day);
  k.append(r.label).push_back('\0');
  k.append(r.place).push_back('\0');
  k.append(day, sizeof day);
  return k;
}

void HomeMemory::add(const MemoryRecord& r) {
  if (r.label.empty() || r.place.empty()) throw Error("home memory: a record needs a label and a place");
  if (!std::isfinite(r.day)) throw Error("home memory: a record's day must be a finite number");
  const auto [it, added] = same_day_.emplace(day_key(r), records_.size());
  if (!added) {  // the same (type, place, day): a find overrides a miss, nothing else changes
    if (r.kind == MemoryKind::kFound && records_[it->second].kind == MemoryKind::kMissed) records_[it->second] = r;
    return;
  }
  by_label_[r.label].push_back(records_.size());
  records_.push_back(r);
}

void HomeMemory::reindex() {
  by_label_.clear();
  same_day_.clear();
  for (size_t i = 0; i < records_.size(); ++i) {
    by_label_[records_[i].label].push_back(i);
    same_day_.emplace(day_key(records_[i]), i);
  }
}

void HomeMemory::add(const std::vector<MemoryRecord>& records) {
  for (const auto& r : records) add(r);
}

size_t HomeMemory::forget(std::string_view label) {
  const size_t before = records_.size();
  records_.erase(
      std::remove_if(records_.begin(), records_.end(), [&](const MemoryRecord& r) { return r.label == label; }),
      records_.end());
  reindex();
  return before - records_.size();
}

size_t HomeMemory::forget_all() {
  const size_t n = records_.size();
  records_.clear();
  reindex();
  return n;
}

double HomeMemory::latest_day() const {
  double d = 0;
  for (const auto& r : records_) d = std::max(d, r.day);
  return d;
}

std::optional<Eigen::Vector3f> HomeMemory::last_position(std::string_view label, std::string_view place) const {
  const auto it = by_label_.find(std::string(label));
  if (it == by_label_.end()) return std::nullopt;
  const MemoryRecord* best = nullptr;
  for (size_t i : it->second) {
    const MemoryRecord& r = records_[i];
    if (r.kind == MemoryKind::kFound && r.position && r.place == place && (best == nullptr || r.day >= best->day))
      best = &r;
  }
  return best ? best->position : std::nullopt;
}

std::vector<std::string> HomeMemory::labels_at(std::string_view place) const {
  std::vector<std::string> out;
  for (const auto& r : records_)
    if (r.kind == MemoryKind::kFound && r.place == place && std::find(out.begin(), out.end(), r.label) == out.end())
      out.push_back(r.label);
  return out;
}

std::vector<double> HomeMemory::belief(std::string_view label, const std::vector<std::string>& places,
                                       const std::vector<double>& shares, double now) const {
  if (places.size() != shares.size()) throw Error("home memory: belief needs one share per place");
  const auto it = by_label_.find(std::string(label));
  if (it == by_label_.end()) return shares;
  // This type's records at the candidate places, in time order (stable: the order added).
  std::vector<std::pair<size_t, const MemoryRecord*>> mine;
  for (size_t i : it->second) {
    const MemoryRecord& r = records_[i];
    const auto p = std::find(places.begin(), places.end(), r.place);
    if (p != places.end()) mine.emplace_back(static_cast<size_t>(p - places.begin()), &r);
  }
  if (mine.empty()) return shares;
  std::stable_sort(mine.begin(), mine.end(),
                   [](const auto& a, const auto& b) { return a.second->day < b.second->day; });
  // The prior's pseudo-counts: its shares normalised over the candidates (a link probability
  // without a support head does not sum to 1), scaled to prior_strength in all.
  double prior_total = 0;
  for (double s : shares) prior_total += std::max(0.0, s);
  std::vector<double> alpha(shares.size(),
                            prior_total > 0 ? 0.0 : options_.prior_strength / static_cast<double>(shares.size()));
  for (size_t p = 0; p < shares.size() && prior_total > 0; ++p)
    alpha[p] = options_.prior_strength * std::max(0.0, shares[p]) / prior_total;
  for (const auto& [p, r] : mine) {
    const double w = std::pow(0.5, std::max(0.0, now - r->day) / options_.half_life_days);
    if (r->kind == MemoryKind::kFound) {
      alpha[p] += w;
      continue;
    }
    double others = 0;
    for (size_t q = 0; q < alpha.size(); ++q) others += q == p ? 0.0 : alpha[q];
    if (!(others > 0)) continue;
    const double scale = 1.0 + w * options_.miss_weight / others;
    for (size_t q = 0; q < alpha.size(); ++q)
      if (q != p) alpha[q] *= scale;
  }
  double total = 0;
  for (double a : alpha) total += a;
  if (!(total > 0)) return shares;
  for (double& a : alpha) a /= total;
  return alpha;
}

MemoryRecorder::MemoryRecorder(const HomeMemory* memory, std::string target, double day, int sightings)
    : memory_(memory), target_(std::move(target)), day_(day), sightings_(std::max(1, sightings)) {}

void MemoryRecorder::seen(const SceneGraph& places, const std::string& label, const Eigen::Vector3f& position,
                          int parent) {
  const int p = attribute_place(places, position, parent);
  if (p < 0) return;
  if (sightings_ > 1) {
    constexpr float kSameSpot_m = 0.5f;
    auto it = std::find_if(sightings_seen_.begin(), sightings_seen_.end(), [&](const Sighting& s) {
      return s.label == label && (s.position - position).norm() <= kSameSpot_m;
    });
    if (it == sightings_seen_.end()) it = sightings_seen_.insert(sightings_seen_.end(), Sighting{label, position, 0});
    if (++it->count < sightings_) return;
  }
  std::string place = place_key(places.object(p));
  for (Found& f : found_)
    if (f.label == label && f.place == place) {
      f.position = position;  // the latest sighting
      return;
    }
  found_.push_back({label, std::move(place), position});
}

void MemoryRecorder::looked_at(const SceneGraph& places, int place) {
  if (place < 0 || place >= places.size() || !places.object(place).stationary) return;
  std::string key = place_key(places.object(place));
  if (std::find(looked_.begin(), looked_.end(), key) == looked_.end()) looked_.push_back(std::move(key));
}

std::vector<MemoryRecord> MemoryRecorder::records() const {
  std::vector<MemoryRecord> out;
  for (const Found& f : found_) out.push_back({f.label, f.place, day_, MemoryKind::kFound, f.position});
  for (const auto& place : looked_) {
    std::vector<std::string> expected;  // no target: only what memory expected there
    if (!target_.empty()) expected.push_back(target_);
    if (memory_)
      for (auto& l : memory_->labels_at(place))
        if (l != target_) expected.push_back(std::move(l));
    for (const auto& label : expected)
      if (std::none_of(found_.begin(), found_.end(),
                       [&](const Found& f) { return f.label == label && f.place == place; }))
        out.push_back({label, place, day_, MemoryKind::kMissed, std::nullopt});
  }
  return out;
}

}  // namespace gnnav::runtime
