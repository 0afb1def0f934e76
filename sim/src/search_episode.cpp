#include "gnnav/sim/search_episode.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "gnnav/sim/thor_links.h"

namespace gnnav::sim {

DetectorSimulator::DetectorSimulator(const SearchWorld& world, const runtime::DetectorProfile& params, bool ideal,
                                     std::vector<std::string> false_positive_classes)
    : world_(world), params_(params), ideal_(ideal), fp_classes_(std::move(false_positive_classes)) {}

double DetectorSimulator::range_of(const std::string& type, const std::string& room_type) const {
  return params_.get(room_type, type).range_m;
}

double DetectorSimulator::reach_of(const std::string& type, const std::string& room_type) const {
  if (ideal_) return ideal_range_m_ > 0 ? ideal_range_m_ : range_of(type, room_type);
  return params_.get(room_type, type).reach_m();
}

runtime::DetectorRates DetectorSimulator::rates_of(const std::string& type, const std::string& room_type) const {
  runtime::DetectorRates d = params_.get(room_type, type);
  if (!ideal_) return d;
  return {1.0, 0.0, ideal_range_m_ > 0 ? ideal_range_m_ : d.range_m, true};
}

std::vector<SeenObject> DetectorSimulator::observe(const runtime::Pose& pose, Rng& rng) const {
  std::vector<SeenObject> out;
  const auto& objects = world_.scene().objects;
  for (size_t i = 0; i < objects.size(); ++i) {
    const int o = static_cast<int>(i);
    if (world_.hidden(o) || objects[i].type == "Floor") continue;
    const runtime::DetectorRates d = params_.get(world_.room_type_of_object(o), objects[i].type);
    const auto p = world_.xz(o);
    if (ideal_) {
      if (world_.in_view(pose, p, ideal_range_m_ > 0 ? ideal_range_m_ : d.range_m))
        out.push_back({objects[i].type, p, objects[i].position.y(), o});
      continue;
    }
    // Fan-far: the class's true-positive rate up to its mean range, then exp(-(d - range)^2).
    if (!world_.in_view(pose, p, d.reach_m())) continue;
    if (rng.uniform_double() < d.detection_probability(world_.distance(pose, p)))
      out.push_back({objects[i].type, p, objects[i].position.y(), o});
  }
  if (ideal_) return out;
  const auto c = world_.grid().cell_center(pose.cell);
  const std::string& here = world_.room_type_at(pose.cell);
  for (const auto& cls : fp_classes_) {
    const runtime::DetectorRates d = params_.get(here, cls);
    if (rng.uniform_double() >= d.false_positive) continue;
    // A point uniformly in the view's sector: angle within the field of view, radius by sqrt.
    const double half = world_.options().fov_deg * std::numbers::pi / 360;
    const double a = pose.heading * std::numbers::pi / 4 + (2 * rng.uniform_double() - 1) * half;
    const double r = d.range_m * std::sqrt(rng.uniform_double());
    out.push_back({cls, {c[0] + r * std::cos(a), c[1] + r * std::sin(a)}, 0.9, -1});
  }
  return out;
}

runtime::DetectorRates told_rates(const runtime::DetectorProfile& profile, const std::string& room_type,
                                  const std::string& cls, bool ideal) {
  std::string room = room_type;
  if (room == "home")
    for (const auto& r : room_types())
      if (profile.has(r, cls)) {
        room = r;
        break;
      }
  runtime::DetectorRates d = profile.get(room, cls);
  if (ideal) d.true_positive = 0.99, d.false_positive = 0.001, d.hard_range = true;
  return d;
}

std::optional<Episode> draw_episode(const SearchWorld& w, int world_index, const std::string& target, uint64_t seed,
                                    bool require_reachable) {
  const auto instances = w.objects_of_type(target);
  std::vector<runtime::Cell> free_cells;
  for (int r = 0; r < w.grid().height(); ++r)
    for (int c = 0; c < w.grid().width(); ++c)
      if (w.grid().free({c, r})) free_cells.push_back({c, r});
  if (instances.empty() || free_cells.empty()) return std::nullopt;
  Rng rng(seed);
  Episode e;
  e.world = world_index;
  e.scene = w.scene().name;
  e.room_type = w.room_type();
  e.target = target;
  e.seed = rng.next();
  for (int draw = 0; draw < 20; ++draw) {
    e.start = {free_cells[rng.below(free_cells.size())], static_cast<int>(rng.below(8))};
    if (const auto d = w.shortest_path_m(e.start.cell, instances)) {
      e.shortest_m = *d;
      return e;
    }
  }
  if (!require_reachable) return e;  // the last draw
  return std::nullopt;
}

namespace {

// The first step the target was in the detector's view, and the first it was truly detected.
void note_target(const SearchWorld& world, const DetectorSimulator& detector, const std::string& target,
                 const Observation& obs, const std::vector<int>& instances, EpisodeResult& r) {
  if (r.first_in_view < 0)
    for (int o : instances)
      if (!world.hidden(o) &&
          world.in_view(obs.pose, world.xz(o), detector.reach_of(target, world.room_type_of_object(o))))
        r.first_in_view = obs.step;
  if (r.first_detected < 0)
    for (const SeenObject& d : obs.detections)
      if (d.type == target && d.object >= 0) r.first_detected = obs.step;
}

}  // namespace

EpisodeResult run_episode(const SearchWorld& world, const Episode& e, SearchAgent& agent,
                          const DetectorSimulator& detector, int max_steps) {
  EpisodeResult r;
  Rng rng(e.seed);
  runtime::Pose pose = e.start;
  r.path.push_back(pose.cell);
  const std::vector<int> instances = world.objects_of_type(e.target);
  Observation obs;
  obs.pose = pose;
  obs.detections = detector.observe(pose, rng);
  obs.steps_left = max_steps;
  note_target(world, detector, e.target, obs, instances, r);
  while (r.steps < max_steps) {
    const auto action = agent.act(obs);
    ++r.steps;
    if (!action) {
      r.done = true;
      r.success = world.success_at(pose, e.target);
      break;
    }
    const runtime::Pose next = world.step(pose, *action);
    r.path_m += world.move_length(pose, next);
    if (!(next.cell == pose.cell)) r.path.push_back(next.cell);
    pose = next;
    obs.pose = pose;
    obs.detections = detector.observe(pose, rng);
    obs.step = r.steps;
    obs.steps_left = max_steps - r.steps;
    note_target(world, detector, e.target, obs, instances, r);
  }
  r.final_pose = pose;
  if (r.success)
    r.spl = e.shortest_m <= 0 ? (r.path_m <= 0 ? 1.0 : 0.0) : e.shortest_m / std::max(r.path_m, e.shortest_m);
  return r;
}

}  // namespace gnnav::sim
