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

}  // namespace

CosPomdpAgent::CosPomdpAgent(const sim::SearchWorld& world, const std::string& target,
                             runtime::DetectorRates target_detection, std::vector<TargetBelief::Correlated> correlated,
                             uint64_t seed, PouctOptions options)
    : world_(world),
      target_(target),
      detection_(target_detection),
      belief_(world, target, target_detection, std::move(correlated)),
      options_(options),
      rng_(seed),
      map_seed_(seed ^ 1000),
      cell_distance_(world.grid()) {
  if (!world.rooms().types.empty())  // a whole home: the header's R
    options_.done_reward = std::max(options_.done_reward, 2.0 * (world.grid().width() + world.grid().height()));
}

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

void CosPomdpAgent::index_free_cells() {
  const auto& g = world_.grid();
  const auto& support = belief_.support();
  for (int r = 0; r < g.height(); ++r)
    for (int c = 0; c < g.width(); ++c)
      if (g.free({c, r})) free_cells_.push_back({c, r});
  nearest_free_.assign(support.size(), 0);
  for (size_t k = 0; k < support.size(); ++k) {
    double bd = std::numeric_limits<double>::infinity();
    for (size_t f = 0; f < free_cells_.size(); ++f)
      if (const double dd = cell_distance_(support[k], free_cells_[f]); dd < bd) bd = dd, nearest_free_[k] = f;
  }
}

void CosPomdpAgent::build_map(const runtime::Pose& pose) {
  // Belief mass per reachable cell: each obstacle cell's mass goes to its nearest free cell
  // (found once: the grid and the belief's cells do not change, only the belief does).
  if (free_cells_.empty()) index_free_cells();
  const std::vector<runtime::Cell>& free_cells = free_cells_;
  const auto& p = belief_.probabilities();
  std::vector<double> mass(free_cells.size(), 0.0);
  if (!free_cells.empty())
    for (size_t k = 0; k < p.size(); ++k) mass[nearest_free_[k]] += p[k];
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
    for (const auto& pl : places_) apart = apart && cell_distance_(pl.cell, free_cells[f]) >= kPlaceSeparationCells;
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
      const double d_cells = cell_distance_(places_[a].cell, support[k]);
      const bool seen =
          d_cells * g.resolution() <= detection_.range_m && world_.line_of_sight(places_[a].cell, support[k]);
      sees_[a][k] = seen;
      reaches_[a][k] = seen && d_cells <= kDoneDistanceCells;
    }
  nearest_place_.assign(support.size(), 0);
  for (size_t k = 0; k < support.size(); ++k) {
    double bd = std::numeric_limits<double>::infinity();
    for (size_t a = 0; a < n; ++a)
      if (const double dd = cell_distance_(places_[a].cell, support[k]); dd < bd)
        bd = dd, nearest_place_[k] = static_cast<int>(a);
  }
}

double CosPomdpAgent::map_mass() const {
  const auto& support = belief_.support();
  const auto& p = belief_.probabilities();
  double m = 0;
  for (size_t k = 0; k < support.size(); ++k)
    for (const auto& pl : places_)
      if (cell_distance_(pl.cell, support[k]) <= 1.5) {  // the cells a place stands for
        m += p[k];
        break;
      }
  return m;
}

// POUCT over (robot place, target cell), from the robot's place (place 0) and a belief sampled
// target. Action codes: a place index (MoveTopo), stay_ = places, done_ = places + 1 (as
// execute() reads them). Every random draw comes from the agent's generator, in the order the
// search makes them.
class CosPomdpAgent::Planner {
 public:
  Planner(CosPomdpAgent& agent, const runtime::Pose& pose);
  int best_action();  // runs the simulations; the root action with the best value

 private:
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
  struct Step {
    int place, reward, obs;
    bool terminal;
  };
  static size_t at(int i) { return static_cast<size_t>(i); }
  std::vector<std::vector<int>> place_geodesics() const;
  std::vector<char> reaches_from(const runtime::Pose& pose) const;
  std::vector<int> actions_at(int place) const;
  bool done_ok(int place, int t, int depth) const;
  Step simulate_step(int place, int t, int a, int depth);
  int rollout_action(int place, int t, int depth);
  double rollout(int place, int t, int depth);
  size_t ucb_choice(const V& node) const;
  int child_of(int v, size_t best, int obs);
  double simulate(int v, int place, int t, int depth);  // one simulation from node v; the discounted return

  CosPomdpAgent& agent_;
  const int stay_, done_;
  std::vector<double> cdf_;            // of the belief, for sampling the target
  std::vector<std::vector<int>> geo_;  // geodesic path cells on the place graph
  std::vector<char> reaches_now_;      // Done from the robot's true pose would succeed
  std::vector<V> tree_;
};

CosPomdpAgent::Planner::Planner(CosPomdpAgent& agent, const runtime::Pose& pose)
    : agent_(agent),
      stay_(static_cast<int>(agent.places_.size())),
      done_(stay_ + 1),
      geo_(place_geodesics()),
      reaches_now_(reaches_from(pose)),
      tree_(1) {
  const auto& p = agent_.belief_.probabilities();
  cdf_.resize(p.size());
  double acc = 0;
  for (size_t k = 0; k < p.size(); ++k) cdf_[k] = (acc += p[k]);
}

// Geodesic distance on the place graph, for the rollout's "closer to the target" move.
std::vector<std::vector<int>> CosPomdpAgent::Planner::place_geodesics() const {
  const int n = stay_;
  const auto& places = agent_.places_;
  std::vector<std::vector<int>> geo(at(n), std::vector<int>(at(n), 1 << 20));
  for (int a = 0; a < n; ++a) {
    geo[at(a)][at(a)] = 0;
    for (int b : places[at(a)].neighbours) geo[at(a)][at(b)] = agent_.place_dist_[at(a)][at(b)];
  }
  for (int k = 0; k < n; ++k)
    for (int a = 0; a < n; ++a)
      for (int b = 0; b < n; ++b)
        geo[at(a)][at(b)] = std::min(geo[at(a)][at(b)], geo[at(a)][at(k)] + geo[at(k)][at(b)]);
  return geo;
}

// Done succeeds as the published reward model says: the target within the goal distance and in
// range and facing. At the root the robot's true heading decides; after a simulated action the
// robot is taken to face the cell (MoveTopo's arrival, Stay's turn: reaches_).
std::vector<char> CosPomdpAgent::Planner::reaches_from(const runtime::Pose& pose) const {
  const sim::SearchWorld& world = agent_.world_;
  const auto& support = agent_.belief_.support();
  std::vector<char> reaches(support.size());
  for (size_t k = 0; k < support.size(); ++k)
    reaches[k] = world.in_view(pose, world.grid().cell_center(support[k]),
                               std::min(agent_.detection_.range_m, kDoneDistanceCells * world.grid().resolution()));
  return reaches;
}

std::vector<int> CosPomdpAgent::Planner::actions_at(int place) const {
  const auto& neighbours = agent_.places_[at(place)].neighbours;
  std::vector<int> a(neighbours.begin(), neighbours.end());
  a.push_back(stay_);
  a.push_back(done_);
  return a;
}

bool CosPomdpAgent::Planner::done_ok(int place, int t, int depth) const {
  return depth == 0 ? reaches_now_[at(t)] != 0 : agent_.reaches_[at(place)][at(t)] != 0;
}

CosPomdpAgent::Planner::Step CosPomdpAgent::Planner::simulate_step(int place, int t, int a, int depth) {
  const int r = static_cast<int>(agent_.options_.done_reward);
  if (a == done_) return {place, done_ok(place, t, depth) ? r : -r, 0, true};
  const int to = a == stay_ ? place : a;
  const int cost = a == stay_ ? 1 : std::max(agent_.place_dist_[at(place)][at(to)], 1);
  const bool seen = agent_.sees_[at(to)][at(t)] && agent_.rng_.uniform_double() < agent_.detection_.true_positive;
  return {to, -cost, seen ? 1 : 0, false};
}

// COS-POMDP's rollout policy: Done when it succeeds, the move that brings the robot closer to
// the target's place, Stay when it would see the target; any action when none applies.
int CosPomdpAgent::Planner::rollout_action(int place, int t, int depth) {
  std::vector<int> preferred;
  if (done_ok(place, t, depth)) preferred.push_back(done_);
  const int goal = agent_.nearest_place_[at(t)];
  for (int m : agent_.places_[at(place)].neighbours)
    if (geo_[at(m)][at(goal)] < geo_[at(place)][at(goal)]) {
      preferred.push_back(m);
      break;
    }
  if (agent_.sees_[at(place)][at(t)] && agent_.rng_.uniform_double() < agent_.detection_.true_positive)
    preferred.push_back(stay_);
  if (preferred.empty()) {
    const auto all = actions_at(place);
    return all[agent_.rng_.below(all.size())];
  }
  return preferred[agent_.rng_.below(preferred.size())];
}

double CosPomdpAgent::Planner::rollout(int place, int t, int depth) {
  const PouctOptions& o = agent_.options_;
  double total = 0, discount = 1;
  for (; depth < o.max_depth; ++depth) {
    const Step s = simulate_step(place, t, rollout_action(place, t, depth), depth);
    total += discount * s.reward;
    if (s.terminal) break;
    discount *= o.discount;
    place = s.place;
  }
  return total;
}

// UCB1, unvisited actions first.
size_t CosPomdpAgent::Planner::ucb_choice(const V& node) const {
  size_t best = 0;
  double best_score = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < node.q.size(); ++i) {
    const Q& q = node.q[i];
    const double score =
        q.visits == 0 ? std::numeric_limits<double>::infinity()
                      : q.value + agent_.options_.exploration * std::sqrt(std::log(node.visits + 1.0) / q.visits);
    if (score > best_score) best_score = score, best = i;
  }
  return best;
}

// The node after action `best` of node v and observation `obs`, added when new.
int CosPomdpAgent::Planner::child_of(int v, size_t best, int obs) {
  auto& children = tree_[at(v)].q[best].child;
  const auto it = children.find(obs);
  if (it != children.end()) return it->second;
  const int child = static_cast<int>(tree_.size());
  children[obs] = child;
  tree_.emplace_back();  // `children` is not used past here: the vector may have grown
  return child;
}

double CosPomdpAgent::Planner::simulate(int v, int place, int t, int depth) {
  if (depth >= agent_.options_.max_depth) return 0;
  if (!tree_[at(v)].expanded) {
    tree_[at(v)].expanded = true;
    for (int a : actions_at(place)) tree_[at(v)].q.push_back(Q{a, 0, 0.0, {}});
    return rollout(place, t, depth);
  }
  const size_t best = ucb_choice(tree_[at(v)]);
  const Step s = simulate_step(place, t, tree_[at(v)].q[best].action, depth);
  double ret = s.reward;
  if (!s.terminal) ret += agent_.options_.discount * simulate(child_of(v, best, s.obs), s.place, t, depth + 1);
  V& node = tree_[at(v)];  // looked up again: the tree may have grown
  ++node.visits;
  Q& q = node.q[best];
  ++q.visits;
  q.value += (ret - q.value) / q.visits;
  return ret;
}

int CosPomdpAgent::Planner::best_action() {
  const int targets = static_cast<int>(cdf_.size());
  const double mass = cdf_.empty() ? 0.0 : cdf_.back();
  for (int s = 0; s < agent_.options_.simulations; ++s) {
    const double u = agent_.rng_.uniform_double() * mass;
    const int t = static_cast<int>(std::lower_bound(cdf_.begin(), cdf_.end(), u) - cdf_.begin());
    simulate(0, 0, std::min(t, targets - 1), 0);
  }
  int best = stay_;
  double best_value = -std::numeric_limits<double>::infinity();
  for (const Q& q : tree_[0].q)
    if (q.visits > 0 && q.value > best_value) best_value = q.value, best = q.action;
  return best;
}

int CosPomdpAgent::choose(const runtime::Pose& pose) { return Planner(*this, pose).best_action(); }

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
    const bool in_reach = cell_distance_(pose.cell, t) <= kDoneDistanceCells && world_.line_of_sight(pose.cell, t);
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

std::optional<runtime::Action> CosPomdpAgent::act(const sim::Observation& obs) {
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
