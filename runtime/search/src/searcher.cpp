#include "gnnav/runtime/searcher.h"

#include <algorithm>
#include <cmath>
#include <deque>

#include "gnnav/common/error.h"

namespace gnnav::runtime {

void SearcherOptions::validate() const {
  auto in = [](double v, double lo, double hi) { return std::isfinite(v) && v >= lo && v <= hi; };
  if (max_steps < 1) throw Error("searcher options: max_steps must be at least 1, not " + std::to_string(max_steps));
  if (!(look_cost > 0) || !std::isfinite(look_cost))
    throw Error("searcher options: look_cost must be a positive number of actions");
  if (!in(prior_weight, 0, 10)) throw Error("searcher options: prior_weight must be in [0, 10]");
  if (!in(surface_weight, 0, 2)) throw Error("searcher options: surface_weight must be in [0, 2]");
  if (!(success_distance_m > 0) || !in(success_distance_m, 0, 10))
    throw Error("searcher options: success_distance_m must be in (0, 10] metres");
  if (!(confirm_probability > 0 && confirm_probability < 1))
    throw Error("searcher options: confirm_probability must be in (0, 1)");
  if (!(final_probability > 0 && final_probability <= confirm_probability))
    throw Error("searcher options: final_probability must be in (0, confirm_probability]");
  if (!(same_place_m > 0) || !in(same_place_m, 0, 5)) throw Error("searcher options: same_place_m must be in (0, 5]");
  if (memory_sightings < 1) throw Error("searcher options: memory_sightings must be at least 1");
  map.validate();
}

const char* phase_name(SearchPhase p) {
  switch (p) {
    case SearchPhase::kSearching: return "searching";
    case SearchPhase::kApproaching: return "approaching";
    case SearchPhase::kVerifying: return "verifying";
    case SearchPhase::kFound: return "found";
    case SearchPhase::kOutOfSteps: return "out_of_steps";
  }
  return "?";
}

namespace {

const SearchMap& checked(const std::shared_ptr<const SearchMap>& map) {
  if (!map) throw Error("searcher: no map given");
  return *map;
}

int turns_between(int a, int b) {
  const int d = ((a - b) % kNumHeadings + kNumHeadings) % kNumHeadings;
  return std::min(d, kNumHeadings - d);
}

}  // namespace

Searcher::Searcher(std::shared_ptr<const SearchMap> map, std::unique_ptr<AreaPrior> prior, int32_t target,
                   std::string target_label, SearcherOptions options)
    : map_(std::move(map)),
      prior_(std::move(prior)),
      target_(target),
      target_label_(std::move(target_label)),
      options_(options),
      planner_(checked(map_).grid()),
      tracker_(map_->target_rates(), options.same_place_m, map_->searchable_area_m2(), map_->options().fov_deg) {
  if (!prior_) throw Error("searcher: no prior given");
  options_.validate();
  for (size_t a = 0; a < map_->areas().size(); ++a) {
    area_scene_id_.push_back(static_cast<int>(a));
    unseen_.emplace_back(map_->areas()[a].points.size(), 1.0);
  }
  next_scene_id_ = static_cast<int>(map_->areas().size());
  ranking_ = first_ranking_ = prior_->rank();  // there from the start, even if the target is in view at once
  for (const KnownObject& k : map_->known()) {
    const Cell c = map_->grid().world_to_cell(k.position.x(), k.position.z());
    seen_.insert({k.label, c.col, c.row});  // known already: not news for the prior
  }
}

const SearchArea& Searcher::area(int a) const {
  const size_t known = map_->areas().size();
  return static_cast<size_t>(a) < known ? map_->areas()[static_cast<size_t>(a)]
                                        : found_areas_[static_cast<size_t>(a) - known];
}

double Searcher::unseen(int a) const {
  const auto& m = unseen_.at(static_cast<size_t>(a));
  double sum = 0;
  for (double x : m) sum += x;
  return m.empty() ? 0.0 : sum / static_cast<double>(m.size());
}

SearchDecision Searcher::step(const Pose& pose, const std::vector<Detection>& detections) {
  if (!map_->grid().contains(pose.cell) || pose.heading < 0 || pose.heading >= kNumHeadings)
    throw Error("searcher: the pose (cell " + std::to_string(pose.cell.col) + ", " + std::to_string(pose.cell.row) +
                ", heading " + std::to_string(pose.heading) + ") is off the map");
  count_actions(pose);
  take_in(pose, detections);
  SearchDecision d = decide(pose);
  d.next = after(pose, d.action);
  return d;
}

// The pose one action leads to (grid_planner.h's conventions).
Pose Searcher::after(const Pose& pose, std::optional<Action> action) {
  if (!action) return pose;
  switch (*action) {
    case Action::kRotateLeft: return {pose.cell, (pose.heading + 1) % kNumHeadings};
    case Action::kRotateRight: return {pose.cell, (pose.heading + kNumHeadings - 1) % kNumHeadings};
    case Action::kMoveAhead: break;
  }
  const auto [dc, dr] = heading_step(pose.heading);
  return {{pose.cell.col + dc, pose.cell.row + dr}, pose.heading};
}

void Searcher::count_actions(const Pose& pose) {
  if (last_pose_) {
    const int moves =
        std::max(std::abs(pose.cell.col - last_pose_->cell.col), std::abs(pose.cell.row - last_pose_->cell.row));
    steps_ += moves + turns_between(pose.heading, last_pose_->heading);
  }
  last_pose_ = pose;
}

// The frame's detections: the target's make sightings; other objects, new ones (by label and
// cell), wait for the next hand-over to the prior.
void Searcher::take_in(const Pose& pose, const std::vector<Detection>& detections) {
  std::vector<std::array<double, 2>> targets;
  for (const Detection& d : detections) {
    const bool is_target = d.category >= 0 ? d.category == target_ : d.label == target_label_;
    if (is_target) {
      targets.push_back({d.position.x(), d.position.z()});
      continue;
    }
    const Cell c = map_->grid().world_to_cell(d.position.x(), d.position.z());
    if (seen_.insert({d.label, c.col, c.row}).second) pending_.push_back(d);
  }
  look_at_areas(pose);
  tracker_.observe(map_->view(), pose, targets);
  if (recorder_) record_memory(pose, detections);
}

// m <- m (1 - p(d)) for every point in view within the detector's reach.
void Searcher::look_at_areas(const Pose& pose) {
  const ViewGeometry& view = map_->view();
  const DetectorRates& rates = map_->target_rates();
  const double reach = rates.reach_m();
  const auto c = view.grid().cell_center(pose.cell);
  for (int a = 0; a < areas(); ++a) {
    const SearchArea& sa = area(a);
    const double dx = std::max({sa.box.x0 - c[0], 0.0, c[0] - sa.box.x1});
    const double dz = std::max({sa.box.z0 - c[1], 0.0, c[1] - sa.box.z1});
    if (std::hypot(dx, dz) > reach) continue;
    auto& m = unseen_[static_cast<size_t>(a)];
    for (size_t i = 0; i < sa.points.size(); ++i) {
      const auto& p = sa.points[i];
      const double d = view.distance(pose, p);
      if (d > reach || !view.in_field_of_view(pose, p)) continue;
      if (!view.line_of_sight(pose.cell, view.grid().world_to_cell(p[0], p[1]))) continue;
      m[i] *= 1.0 - rates.detection_probability(d);
    }
  }
}

void Searcher::record_memory(const Pose& pose, const std::vector<Detection>& detections) {
  for (const Detection& d : detections) recorder_->seen(places_, d.label, d.position, -1);
  for (int p = 0; p < places_.size(); ++p) {
    const auto& pos = places_.object(p).position;
    if (map_->view().in_view(pose, {pos.x(), pos.z()}, options_.success_distance_m)) recorder_->looked_at(places_, p);
  }
}

const Sighting* Searcher::best_sighting() const {
  const Sighting* out = nullptr;
  for (const Sighting& s : tracker_.sightings()) {
    const bool unreachable = std::any_of(unreachable_.begin(), unreachable_.end(), [&](const auto& u) {
      return std::hypot(u[0] - s.xz[0], u[1] - s.xz[1]) <= options_.same_place_m;
    });
    if (!unreachable && (!out || s.log_odds > out->log_odds)) out = &s;
  }
  return out;
}

SearchDecision Searcher::decide(const Pose& pose) {
  const Sighting* best = best_sighting();
  const bool last = steps_ >= options_.max_steps - 1;
  if (best && best->probability() >= (last ? options_.final_probability : options_.confirm_probability) &&
      can_claim(pose, best->xz)) {
    found_ = true;
    plan_ = {};
    goal_ = pose;
    return decision(SearchPhase::kFound, std::nullopt, -1);
  }
  if (steps_ >= options_.max_steps) return decision(SearchPhase::kOutOfSteps, std::nullopt, -1);
  if (best) return pursue(pose, *best);
  pursuing_ = false;
  return search(pose);
}

bool Searcher::can_claim(const Pose& pose, const std::array<double, 2>& xz) const {
  return map_->view().in_view(pose, xz, options_.success_distance_m);
}

// Goes to a pose that sees the sighting within the success distance, and looks at it there.
SearchDecision Searcher::pursue(const Pose& pose, const Sighting& s) {
  area_ = -1;
  if (can_claim(pose, s.xz)) {
    plan_ = {};
    goal_ = pose;
    pursuing_ = true;
    pursued_xz_ = s.xz;
    return decision(SearchPhase::kVerifying, look_action(pose, &s.xz), -1);
  }
  const bool moved = std::hypot(s.xz[0] - pursued_xz_[0], s.xz[1] - pursued_xz_[1]) > 0.1;
  if (!pursuing_ || moved) {
    std::vector<Pose> goals;
    const OccupancyGrid& g = map_->grid();
    const Cell at = g.world_to_cell(s.xz[0], s.xz[1]);
    const int r = static_cast<int>(std::ceil(options_.success_distance_m / g.resolution()));
    for (int row = at.row - r; row <= at.row + r; ++row)
      for (int col = at.col - r; col <= at.col + r; ++col) {
        const Cell c{col, row};
        if (!g.free(c)) continue;
        const Pose p{c, heading_towards(g.cell_center(c), s.xz)};
        if (can_claim(p, s.xz)) goals.push_back(p);
      }
    if (goals.empty() || !plan_to(pose, goals)) {
      unreachable_.push_back(s.xz);  // no pose can claim it: search on (its detections still count)
      pursuing_ = false;
      return decide(pose);
    }
    pursuing_ = true;
    pursued_xz_ = s.xz;
  }
  if (auto a = follow(pose)) return decision(SearchPhase::kApproaching, a, -1);
  return decision(SearchPhase::kVerifying, look_action(pose, &s.xz), -1);
}

// One turn of looking from where the robot is: toward the side that keeps `keep` in view
// within reach when there is one (alternating when both do), else to the left.
Action Searcher::look_action(const Pose& pose, const std::array<double, 2>* keep) {
  if (keep) {
    const bool left = can_claim({pose.cell, (pose.heading + 1) % kNumHeadings}, *keep);
    const bool right = can_claim({pose.cell, (pose.heading + kNumHeadings - 1) % kNumHeadings}, *keep);
    if (left && right)
      last_look_left_ = !last_look_left_;
    else
      last_look_left_ = left || !right;
    return last_look_left_ ? Action::kRotateLeft : Action::kRotateRight;
  }
  return Action::kRotateLeft;
}

SearchDecision Searcher::search(const Pose& pose) {
  const bool arrived = area_ >= 0 && pose == goal_;
  const bool seen_on_the_way =
      area_ >= 0 && gain(area_, area(area_).viewpoints[static_cast<size_t>(viewpoint_)]) < 0.5 * chosen_gain_;
  if (area_ < 0 || arrived || seen_on_the_way) {
    hand_over();
    if (!choose_area(pose)) return decision(SearchPhase::kSearching, Action::kRotateLeft, -1);  // nothing left in sight
  }
  if (pose == goal_)
    return decision(SearchPhase::kSearching, look_action(pose, nullptr), area_scene_id_[static_cast<size_t>(area_)]);
  if (auto a = follow(pose)) return decision(SearchPhase::kSearching, a, area_scene_id_[static_cast<size_t>(area_)]);
  area_ = -1;  // the viewpoint cannot be reached from here after all: choose again next frame
  return decision(SearchPhase::kSearching, Action::kRotateLeft, -1);
}

// What a look from v may still find on the area, given it is there: Σ m_i p_i / N.
double Searcher::gain(int a, const AreaViewpoint& v) const {
  const auto& m = unseen_[static_cast<size_t>(a)];
  double sum = 0;
  for (size_t k = 0; k < v.points.size(); ++k) sum += m[v.points[k]] * v.chance[k];
  return m.empty() ? 0.0 : sum / static_cast<double>(m.size());
}

void Searcher::hand_over() {
  if (pending_.empty()) return;
  for (const Detection& d : pending_) {
    if (d.stationary) {
      found_areas_.push_back(map_->area_for(d.position, std::nullopt));
      area_scene_id_.push_back(next_scene_id_);
      unseen_.emplace_back(found_areas_.back().points.size(), 1.0);
    }
    ++next_scene_id_;
  }
  prior_->observe(pending_);
  pending_.clear();
}

// The header's rule: for each area its viewpoint with the most gain per action, and of those the
// area whose share times that is largest (or, without weighing the drive, share times gain).
bool Searcher::choose_area(const Pose& pose) {
  ranking_ = prior_->rank();
  const std::vector<double> share = weighed_shares();
  const std::vector<int> moves = drive_moves(pose.cell);
  const OccupancyGrid& g = map_->grid();
  const auto here = g.cell_center(pose.cell);
  int best_area = -1, best_view = -1;
  double best_value = 0, best_gain = 0;
  for (int a = 0; a < areas(); ++a) {
    const double s =
        share[static_cast<size_t>(a)] * std::pow(static_cast<double>(area(a).points.size()), options_.surface_weight);
    if (s <= 0) continue;
    const auto& views = area(a).viewpoints;
    int view = -1;
    double view_rate = 0, view_gain = 0;
    for (size_t j = 0; j < views.size(); ++j) {
      const AreaViewpoint& v = views[j];
      const int m = moves[static_cast<size_t>(v.pose.cell.row) * static_cast<size_t>(g.width()) +
                          static_cast<size_t>(v.pose.cell.col)];
      if (m < 0) continue;
      const double gv = gain(a, v);
      if (gv <= 0) continue;
      const int dir = m == 0 ? pose.heading : heading_towards(here, g.cell_center(v.pose.cell));
      const double cost = m + turns_between(pose.heading, dir) + turns_between(dir, v.pose.heading);
      const double rate = gv / (cost + options_.look_cost);
      if (rate > view_rate) view_rate = rate, view = static_cast<int>(j), view_gain = gv;
    }
    if (view < 0) continue;
    const double value = s * (options_.weigh_drive ? view_rate : view_gain);
    if (value > best_value) best_value = value, best_area = a, best_view = view, best_gain = view_gain;
  }
  if (best_area < 0) return false;
  area_ = best_area;
  viewpoint_ = best_view;
  chosen_gain_ = best_gain;
  goal_ = area(area_).viewpoints[static_cast<size_t>(viewpoint_)].pose;
  const int id = area_scene_id_[static_cast<size_t>(area_)];
  if (visited_.empty() || visited_.back() != id) visited_.push_back(id);
  plan_ = {};
  return pose == goal_ || plan_to(pose, {goal_});
}

// Per area, the prior's share tempered to s^α (an area the prior does not rank: the mean
// share), then, with a home's memory, the memory's posterior over the known areas with the
// tempered shares as its prior (home_memory.h): what this home taught is weighed as it is.
std::vector<double> Searcher::weighed_shares() const {
  std::vector<double> share(unseen_.size(), -1);
  double mean = 0;
  for (const Ranked& r : ranking_) mean += r.share;
  mean = ranking_.empty() ? 1.0 : mean / static_cast<double>(ranking_.size());
  for (const Ranked& r : ranking_)
    for (size_t a = 0; a < area_scene_id_.size(); ++a)
      if (area_scene_id_[a] == r.object) share[a] = r.share;
  for (double& x : share) x = std::pow(std::max(x < 0 ? mean : x, 0.0), options_.prior_weight);
  if (!memory_) return share;
  const size_t known = map_->areas().size();
  std::vector<std::string> places;
  std::vector<double> tempered(share.begin(), share.begin() + static_cast<long>(known));
  double sum = 0;
  bool found_here = false;  // memory has found the target on one of these areas
  for (size_t a = 0; a < known; ++a) {
    places.push_back(place_key(places_.object(static_cast<int>(a))));
    sum += share[a];
    found_here = found_here || memory_->last_position(memory_label_, places.back()).has_value();
  }
  // Misses alone say where the target was not seen, not where it is: a fixture found on none of
  // the areas (a television on the wall) would be pushed away from the furniture it stands by.
  if (!found_here) return share;
  const std::vector<double> belief = memory_->belief(memory_label_, places, tempered, memory_day_);
  double belief_sum = 0;
  for (double b : belief) belief_sum += b;
  for (size_t a = 0; a < known && belief_sum > 0; ++a) share[a] = belief[a] / belief_sum * sum;
  return share;
}

// Moves from `from` to every cell (-1: unreachable), as the planner moves: 8 neighbours, a
// diagonal only past two free cells.
std::vector<int> Searcher::drive_moves(Cell from) const {
  const OccupancyGrid& g = map_->grid();
  const auto at = [&](Cell c) {
    return static_cast<size_t>(c.row) * static_cast<size_t>(g.width()) + static_cast<size_t>(c.col);
  };
  std::vector<int> d(static_cast<size_t>(g.width()) * static_cast<size_t>(g.height()), -1);
  if (!g.free(from)) return d;
  std::deque<Cell> queue{from};
  d[at(from)] = 0;
  while (!queue.empty()) {
    const Cell c = queue.front();
    queue.pop_front();
    for (int h = 0; h < kNumHeadings; ++h) {
      const auto [dc, dr] = heading_step(h);
      const Cell n{c.col + dc, c.row + dr};
      if (!g.free(n) || d[at(n)] >= 0) continue;
      if (dc != 0 && dr != 0 && (!g.free({c.col + dc, c.row}) || !g.free({c.col, c.row + dr}))) continue;
      d[at(n)] = d[at(c)] + 1;
      queue.push_back(n);
    }
  }
  return d;
}

bool Searcher::plan_to(const Pose& from, const std::vector<Pose>& goals) {
  PlanResult r = planner_.plan(from, goals);
  plan_ = {};
  if (!r.found()) return false;
  plan_.actions = std::move(r.actions);
  plan_.states = std::move(r.states);
  goal_ = plan_.states.back();
  return true;
}

// The plan's next action from `pose`; a robot that is off the plan (it drove its own way, or
// was pushed) gets a new plan to the same goal. None at the goal or when it cannot be reached.
std::optional<Action> Searcher::follow(const Pose& pose) {
  if (pose == goal_) return std::nullopt;
  for (size_t k = plan_.next; k < plan_.actions.size(); ++k)
    if (plan_.states[k] == pose) {
      plan_.next = k + 1;
      return plan_.actions[k];
    }
  if (!plan_to(pose, {goal_}) || plan_.actions.empty()) return std::nullopt;
  plan_.next = 1;
  return plan_.actions[0];
}

SearchDecision Searcher::decision(SearchPhase phase, std::optional<Action> action, int area) const {
  SearchDecision d;
  d.phase = phase;
  d.action = action;
  d.goal = goal_;
  d.area = area;
  if (const Sighting* s = tracker_.best()) d.confidence = s->probability();
  return d;
}

void Searcher::use_memory(const HomeMemory& memory, std::string label, double day) {
  memory_ = &memory;
  memory_label_ = label;
  memory_day_ = day;
  places_ = known_scene(map_->known());
  recorder_.emplace(&memory, std::move(label), day, options_.memory_sightings);
}

std::vector<MemoryRecord> Searcher::memory_records() const {
  return recorder_ ? recorder_->records() : std::vector<MemoryRecord>{};
}

}  // namespace gnnav::runtime
