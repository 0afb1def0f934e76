#include "gnnav/eval/cos_pomdp_agent.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>

namespace gnnav::eval {
namespace {

constexpr int kPlaceSamples = 20;
constexpr double kPlaceSeparationCells = 4.0;
constexpr int kPlaceDegree = 4;
constexpr double kMapCoverage = 0.5;        // rebuild when the places hold less belief than this
constexpr double kDoneDistanceCells = 3.2;  // COS-POMDP: 1.0 m / 0.25 m * 0.8

double cell_distance(runtime::Cell a, runtime::Cell b) { return std::hypot(a.col - b.col, a.row - b.row); }

}  // namespace

CosPomdpAgent::CosPomdpAgent(const SearchWorld& world, const std::string& target, ClassDetection target_detection,
                             std::vector<TargetBelief::Correlated> correlated, uint64_t seed, PouctOptions options)
    : world_(world),
      target_(target),
      detection_(target_detection),
      belief_(world, target, target_detection, std::move(correlated)),
      options_(options),
      rng_(seed),
      map_seed_(seed ^ 1000) {}

std::vector<int> CosPomdpAgent::bfs_cells(runtime::Cell from) const {
  const auto& g = world_.grid();
  std::vector<int> d(static_cast<size_t>(g.width()) * static_cast<size_t>(g.height()), -1);
  if (!g.free(from)) return d;
  std::deque<runtime::Cell> q{from};
  d[static_cast<size_t>(from.row) * static_cast<size_t>(g.width()) + static_cast<size_t>(from.col)] = 0;
  while (!q.empty()) {
    const runtime::Cell c = q.front();
    q.pop_front();
    const int dc = d[static_cast<size_t>(c.row) * static_cast<size_t>(g.width()) + static_cast<size_t>(c.col)];
    for (int k = 0; k < runtime::kNumHeadings; ++k) {
      const runtime::Cell n = world_.step({c, k}, runtime::Action::kMoveAhead).cell;
      int& dn = d[static_cast<size_t>(n.row) * static_cast<size_t>(g.width()) + static_cast<size_t>(n.col)];
      if (dn >= 0) continue;
      dn = dc + 1;
      q.push_back(n);
    }
  }
  return d;
}

void CosPomdpAgent::build_map(const runtime::Pose& pose) {
  const auto& g = world_.grid();
  const auto& support = belief_.support();
  const auto& p = belief_.probabilities();
  // Belief mass per reachable cell: each obstacle cell's mass goes to its nearest free cell.
  std::vector<runtime::Cell> free_cells;
  for (int r = 0; r < g.height(); ++r)
    for (int c = 0; c < g.width(); ++c)
      if (g.free({c, r})) free_cells.push_back({c, r});
  std::vector<double> mass(free_cells.size(), 0.0);
  for (size_t k = 0; k < support.size(); ++k) {
    size_t best = 0;
    double bd = std::numeric_limits<double>::infinity();
    for (size_t f = 0; f < free_cells.size(); ++f)
      if (const double dd = cell_distance(support[k], free_cells[f]); dd < bd) bd = dd, best = f;
    if (!free_cells.empty()) mass[best] += p[k];
  }
  // Places: the robot's cell, then samples by mass at least kPlaceSeparationCells apart. The
  // sampler restarts from the same seed at every rebuild, as the published code does.
  places_.clear();
  places_.push_back({pose.cell, {}});
  // The reachable cell holding the most belief is always a place, however near the robot:
  // without it a concentrated belief leaves no place to finish from (the published agent has a
  // local searcher for that last stretch, which is not released).
  if (!mass.empty()) {
    const size_t top = static_cast<size_t>(std::max_element(mass.begin(), mass.end()) - mass.begin());
    if (!(free_cells[top] == pose.cell)) places_.push_back({free_cells[top], {}});
  }
  Rng rng(map_seed_);
  double total = 0;
  for (double m : mass) total += m;
  for (int s = 0; s < kPlaceSamples && total > 0; ++s) {
    double u = rng.uniform_double() * total;
    size_t f = 0;
    while (f + 1 < mass.size() && u >= mass[f]) u -= mass[f], ++f;
    bool apart = true;
    for (const auto& pl : places_) apart = apart && cell_distance(pl.cell, free_cells[f]) >= kPlaceSeparationCells;
    if (apart) places_.push_back({free_cells[f], {}});
  }
  connect();
}

void CosPomdpAgent::connect() {
  const auto& g = world_.grid();
  const auto& support = belief_.support();
  for (auto& pl : places_) pl.neighbours.clear();
  const size_t n = places_.size();
  // Edges to the nearest places, both ways; path lengths by breadth-first search.
  place_dist_.assign(n, std::vector<int>(n, 0));
  for (size_t a = 0; a < n; ++a) {
    const auto d = bfs_cells(places_[a].cell);
    for (size_t b = 0; b < n; ++b) {
      const int v = d[static_cast<size_t>(places_[b].cell.row) * static_cast<size_t>(g.width()) +
                      static_cast<size_t>(places_[b].cell.col)];
      place_dist_[a][b] = v < 0 ? 1 << 20 : v;
    }
  }
  for (size_t a = 0; a < n; ++a) {
    std::vector<size_t> order;
    for (size_t b = 0; b < n; ++b)
      if (b != a && place_dist_[a][b] < (1 << 20)) order.push_back(b);
    std::sort(order.begin(), order.end(), [&](size_t x, size_t y) { return place_dist_[a][x] < place_dist_[a][y]; });
    for (size_t i = 0; i < order.size() && i < static_cast<size_t>(kPlaceDegree); ++i) {
      auto& na = places_[a].neighbours;
      auto& nb = places_[order[i]].neighbours;
      if (std::find(na.begin(), na.end(), static_cast<int>(order[i])) == na.end())
        na.push_back(static_cast<int>(order[i]));
      if (std::find(nb.begin(), nb.end(), static_cast<int>(a)) == nb.end()) nb.push_back(static_cast<int>(a));
    }
  }
  // What each place sees (facing the cell, as MoveTopo's arrival does) and where Done succeeds.
  sees_.assign(n, std::vector<char>(support.size(), 0));
  reaches_.assign(n, std::vector<char>(support.size(), 0));
  for (size_t a = 0; a < n; ++a)
    for (size_t k = 0; k < support.size(); ++k) {
      const double d_cells = cell_distance(places_[a].cell, support[k]);
      const bool seen =
          d_cells * g.resolution() <= detection_.range_m && world_.line_of_sight(places_[a].cell, support[k]);
      sees_[a][k] = seen;
      reaches_[a][k] = seen && d_cells <= kDoneDistanceCells;
    }
  nearest_place_.assign(support.size(), 0);
  for (size_t k = 0; k < support.size(); ++k) {
    double bd = std::numeric_limits<double>::infinity();
    for (size_t a = 0; a < n; ++a)
      if (const double dd = cell_distance(places_[a].cell, support[k]); dd < bd)
        bd = dd, nearest_place_[k] = static_cast<int>(a);
  }
}

double CosPomdpAgent::map_mass() const {
  const auto& support = belief_.support();
  const auto& p = belief_.probabilities();
  double m = 0;
  for (size_t k = 0; k < support.size(); ++k)
    for (const auto& pl : places_)
      if (cell_distance(pl.cell, support[k]) <= 1.5) {  // the cells a place stands for
        m += p[k];
        break;
      }
  return m;
}

// POUCT over (robot place, target cell). Action codes: a place index (MoveTopo), kStay, kDone.
int CosPomdpAgent::choose(const runtime::Pose& pose) {
  const int n = static_cast<int>(places_.size());
  const int kStay = n, kDone = n + 1;
  const auto& p = belief_.probabilities();
  std::vector<double> cdf(p.size());
  double acc = 0;
  for (size_t k = 0; k < p.size(); ++k) cdf[k] = (acc += p[k]);
  // Geodesic distance on the place graph, for the rollout's "closer to the target" move.
  std::vector<std::vector<int>> geo(static_cast<size_t>(n), std::vector<int>(static_cast<size_t>(n), 1 << 20));
  for (int a = 0; a < n; ++a) {
    geo[static_cast<size_t>(a)][static_cast<size_t>(a)] = 0;
    for (int b : places_[static_cast<size_t>(a)].neighbours)
      geo[static_cast<size_t>(a)][static_cast<size_t>(b)] = place_dist_[static_cast<size_t>(a)][static_cast<size_t>(b)];
  }
  for (int k = 0; k < n; ++k)
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        geo[static_cast<size_t>(a)][static_cast<size_t>(b)] = std::min(
            geo[static_cast<size_t>(a)][static_cast<size_t>(b)],
            geo[static_cast<size_t>(a)][static_cast<size_t>(k)] + geo[static_cast<size_t>(k)][static_cast<size_t>(b)]);

  struct Q {
    int action, visits = 0;
    double value = 0;
    std::map<int, int> child;  // observation (0 none, 1 target detected) -> node index
  };
  struct V {
    int visits = 0;
    bool expanded = false;
    std::vector<Q> q;
  };
  std::vector<V> tree(1);
  auto actions_at = [&](int place) {
    std::vector<int> a(places_[static_cast<size_t>(place)].neighbours.begin(),
                       places_[static_cast<size_t>(place)].neighbours.end());
    a.push_back(kStay);
    a.push_back(kDone);
    return a;
  };
  struct Step {
    int place, reward, obs;
    bool terminal;
  };
  // Done succeeds as the published reward model says: the target within the goal distance and
  // in range and facing. At the root the robot's true heading decides; after a simulated
  // action the robot is taken to face the cell (MoveTopo's arrival, Stay's turn).
  std::vector<char> reaches_now(p.size());
  for (size_t k = 0; k < p.size(); ++k)
    reaches_now[k] = world_.in_view(pose, world_.grid().cell_center(belief_.support()[k]),
                                    std::min(detection_.range_m, kDoneDistanceCells * world_.grid().resolution()));
  auto done_ok = [&](int place, int t, int depth) {
    return depth == 0 ? reaches_now[static_cast<size_t>(t)] != 0
                      : reaches_[static_cast<size_t>(place)][static_cast<size_t>(t)] != 0;
  };
  auto simulate_step = [&](int place, int t, int a, int depth) -> Step {
    if (a == kDone) return {place, done_ok(place, t, depth) ? 100 : -100, 0, true};
    const int to = a == kStay ? place : a;
    const int cost = a == kStay ? 1 : std::max(place_dist_[static_cast<size_t>(place)][static_cast<size_t>(to)], 1);
    const bool seen =
        sees_[static_cast<size_t>(to)][static_cast<size_t>(t)] && rng_.uniform_double() < detection_.true_positive;
    return {to, -cost, seen ? 1 : 0, false};
  };
  auto rollout_action = [&](int place, int t, int depth) {
    std::vector<int> preferred;
    if (done_ok(place, t, depth)) preferred.push_back(kDone);
    const int goal = nearest_place_[static_cast<size_t>(t)];
    for (int m : places_[static_cast<size_t>(place)].neighbours)
      if (geo[static_cast<size_t>(m)][static_cast<size_t>(goal)] <
          geo[static_cast<size_t>(place)][static_cast<size_t>(goal)]) {
        preferred.push_back(m);
        break;
      }
    if (sees_[static_cast<size_t>(place)][static_cast<size_t>(t)] && rng_.uniform_double() < detection_.true_positive)
      preferred.push_back(kStay);
    if (preferred.empty()) {
      const auto all = actions_at(place);
      return all[rng_.below(all.size())];
    }
    return preferred[rng_.below(preferred.size())];
  };
  auto rollout = [&](int place, int t, int depth) {
    double total = 0, discount = 1;
    for (; depth < options_.max_depth; ++depth) {
      const Step s = simulate_step(place, t, rollout_action(place, t, depth), depth);
      total += discount * s.reward;
      if (s.terminal) break;
      discount *= options_.discount;
      place = s.place;
    }
    return total;
  };
  // One simulation from node v at `depth`; returns the discounted return.
  auto simulate = [&](auto&& self, int v, int place, int t, int depth) -> double {
    if (depth >= options_.max_depth) return 0;
    if (!tree[static_cast<size_t>(v)].expanded) {
      tree[static_cast<size_t>(v)].expanded = true;
      for (int a : actions_at(place)) tree[static_cast<size_t>(v)].q.push_back(Q{a, 0, 0.0, {}});
      return rollout(place, t, depth);
    }
    // UCB1, unvisited actions first.
    V& node = tree[static_cast<size_t>(v)];
    size_t best = 0;
    double best_score = -std::numeric_limits<double>::infinity();
    for (size_t i = 0; i < node.q.size(); ++i) {
      const Q& q = node.q[i];
      const double score = q.visits == 0
                               ? std::numeric_limits<double>::infinity()
                               : q.value + options_.exploration * std::sqrt(std::log(node.visits + 1.0) / q.visits);
      if (score > best_score) best_score = score, best = i;
    }
    const int a = node.q[best].action;
    const Step s = simulate_step(place, t, a, depth);
    double ret = s.reward;
    if (!s.terminal) {
      auto it = tree[static_cast<size_t>(v)].q[best].child.find(s.obs);
      int child;
      if (it == tree[static_cast<size_t>(v)].q[best].child.end()) {
        child = static_cast<int>(tree.size());
        tree[static_cast<size_t>(v)].q[best].child[s.obs] = child;
        tree.emplace_back();
      } else {
        child = it->second;
      }
      ret += options_.discount * self(self, child, s.place, t, depth + 1);
    }
    V& node2 = tree[static_cast<size_t>(v)];  // the vector may have grown
    ++node2.visits;
    Q& q = node2.q[best];
    ++q.visits;
    q.value += (ret - q.value) / q.visits;
    return ret;
  };
  for (int s = 0; s < options_.simulations; ++s) {
    const double u = rng_.uniform_double() * acc;
    const int t = static_cast<int>(std::lower_bound(cdf.begin(), cdf.end(), u) - cdf.begin());
    simulate(simulate, 0, 0, std::min(t, static_cast<int>(p.size()) - 1), 0);
  }
  int best = kStay;
  double best_value = -std::numeric_limits<double>::infinity();
  for (const Q& q : tree[0].q)
    if (q.visits > 0 && q.value > best_value) best_value = q.value, best = q.action;
  return best;
}

std::optional<runtime::Action> CosPomdpAgent::execute(int action, const runtime::Pose& pose) {
  const int n = static_cast<int>(places_.size());
  if (action == n + 1) return std::nullopt;  // Done
  if (action < n) {
    if (action != goal_ || next_ >= plan_.size()) {
      goal_ = action;
      std::vector<runtime::Pose> goals;
      for (int h = 0; h < runtime::kNumHeadings; ++h) goals.push_back({places_[static_cast<size_t>(action)].cell, h});
      const auto plan = runtime::GridPlanner(world_.grid()).plan(pose, goals);
      plan_ = plan.found() ? plan.actions : std::vector<runtime::Action>{};
      next_ = 0;
    }
    if (next_ < plan_.size()) return plan_[next_++];
  }
  // Stay (or already at the place): a local search. If the most likely cell is not yet in
  // reach, step towards a viewpoint of it; if it is, turn to face it.
  goal_ = -1;
  {
    const runtime::Cell t = belief_.support()[static_cast<size_t>(belief_.argmax())];
    const auto tc = world_.grid().cell_center(t);
    const bool in_reach = cell_distance(pose.cell, t) <= kDoneDistanceCells && world_.line_of_sight(pose.cell, t);
    if (!in_reach) {
      runtime::ViewpointOptions vo;
      vo.max_distance_m = kDoneDistanceCells * world_.grid().resolution();
      vo.require_line_of_sight = false;
      std::vector<runtime::Pose> goals;
      for (const auto& v : runtime::viewpoints(world_.grid(), tc, vo))
        if (world_.line_of_sight(v.cell, t)) goals.push_back(v);
      if (!goals.empty()) {
        const auto plan = runtime::GridPlanner(world_.grid()).plan(pose, goals);
        if (plan.found() && !plan.actions.empty()) return plan.actions.front();
      }
    }
  }
  const auto& support = belief_.support();
  const auto& p = belief_.probabilities();
  int best = -1;
  for (size_t k = 0; k < support.size(); ++k) {
    const auto c = world_.grid().cell_center(support[k]);
    if (world_.distance(pose, c) > detection_.range_m || !world_.line_of_sight(pose.cell, support[k])) continue;
    if (best < 0 || p[k] > p[static_cast<size_t>(best)]) best = static_cast<int>(k);
  }
  if (best < 0) return runtime::Action::kRotateLeft;
  const int want = runtime::heading_towards(world_.grid().cell_center(pose.cell),
                                            world_.grid().cell_center(support[static_cast<size_t>(best)]));
  if (want == pose.heading) return runtime::Action::kRotateLeft;
  return ((want - pose.heading + runtime::kNumHeadings) % runtime::kNumHeadings) <= 4 ? runtime::Action::kRotateLeft
                                                                                      : runtime::Action::kRotateRight;
}

std::optional<runtime::Action> CosPomdpAgent::act(const Observation& obs) {
  belief_.update(obs);
  if (places_.empty() || map_mass() < kMapCoverage) {
    build_map(obs.pose);  // resampled: the macro action in progress belongs to the old map
    goal_ = -1;
    plan_.clear();
  }
  // A MoveTopo in progress goes on; the agent plans again when its macro action completes, as
  // the published agent does (its goal handler runs the macro to its end).
  if (goal_ >= 0 && next_ < plan_.size()) return plan_[next_++];
  if (!(places_[0].cell == obs.pose.cell)) {
    places_[0].cell = obs.pose.cell;  // the robot's own place follows the robot
    connect();
  }
  return execute(choose(obs.pose), obs.pose);
}

}  // namespace gnnav::eval
