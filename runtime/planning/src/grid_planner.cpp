#include "gnnav/runtime/grid_planner.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <limits>
#include <numbers>
#include <queue>
#include <unordered_map>
#include <unordered_set>

#include "gnnav/common/error.h"

namespace gnnav::runtime {
namespace {

constexpr std::array<std::array<int, 2>, kNumHeadings> kSteps = {
    {{1, 0}, {1, 1}, {0, 1}, {-1, 1}, {-1, 0}, {-1, -1}, {0, -1}, {1, -1}}};

int wrap_heading(int h) { return ((h % kNumHeadings) + kNumHeadings) % kNumHeadings; }

// Fewest 45-degree turns between two headings.
int rotation_distance(int a, int b) {
  const int d = std::abs(wrap_heading(a) - wrap_heading(b));
  return std::min(d, kNumHeadings - d);
}

std::string describe(const Pose& p) {
  return "(" + std::to_string(p.cell.col) + ", " + std::to_string(p.cell.row) + ") heading " +
         std::to_string(p.heading);
}

// A pose's state index, (row * width + col) * 8 + heading.
std::int64_t state_index(std::int64_t width, const Pose& p) {
  return ((static_cast<std::int64_t>(p.cell.row) * width + p.cell.col) * kNumHeadings) + p.heading;
}

// Why the planner cannot start: bad options or a bad start pose (status and reason set in
// `result`); false if it can.
bool reject_search(const OccupancyGrid& grid, const PlannerOptions& options, const Pose& start, PlanResult& result) {
  auto positive = [](double c) { return std::isfinite(c) && c > 0; };
  if (!positive(options.straight_move_cost) || !positive(options.diagonal_move_cost) ||
      !positive(options.rotation_cost) || options.max_expansions <= 0) {
    result.status = PlanResult::Status::kInvalidOptions;
    result.reason = "planner costs must be positive and finite and max_expansions positive";
    return true;
  }
  if (start.heading < 0 || start.heading >= kNumHeadings) {
    result.status = PlanResult::Status::kInvalidStart;
    result.reason = "start " + describe(start) + " has a heading outside 0..7";
    return true;
  }
  if (!grid.free(start.cell)) {
    result.status = PlanResult::Status::kInvalidStart;
    result.reason =
        "start " + describe(start) + (grid.contains(start.cell) ? " is not on a free cell" : " is outside the grid");
    return true;
  }
  return false;
}

// The A* bookkeeping of one search. Only touched states are stored (a hash map, not
// width*height*8 arrays), so memory follows max_expansions, not the map size.
class PoseSearch {
 public:
  struct Node {
    double g;
    std::int64_t parent;
    Action via;
    bool closed;
  };
  struct Open {
    double f, g;
    std::int64_t id;
  };

  PoseSearch(const OccupancyGrid& grid, const PlannerOptions& options,
             const std::function<double(const Pose&)>& heuristic)
      : grid_(grid), options_(options), heuristic_(heuristic), width_(grid.width()) {
    // Room for the poses a search usually touches, not for the budget: a million buckets
    // zeroed for every plan were a third of an object-search benchmark's time. The map
    // grows when a search needs more (nothing iterates it, so the order does not matter).
    const std::int64_t poses = static_cast<std::int64_t>(grid.width()) * grid.height() * kNumHeadings;
    nodes_.reserve(static_cast<std::size_t>(std::min<std::int64_t>({options.max_expansions, poses, 1 << 14})));
  }

  Pose pose_of(std::int64_t i) const {
    const int h = static_cast<int>(i % kNumHeadings);
    const std::int64_t c = i / kNumHeadings;
    return Pose{{static_cast<int>(c % width_), static_cast<int>(c / width_)}, h};
  }

  void seed(const Pose& start) {
    const std::int64_t start_id = state_index(width_, start);
    nodes_[start_id] = {0.0, -1, Action::kMoveAhead, false};
    open_.push({heuristic_(start), 0.0, start_id});
  }

  // The next open state (closed now), skipping stale queue entries; false when none is left.
  bool pop(Open& top) {
    while (!open_.empty()) {
      top = open_.top();
      open_.pop();
      Node& node = nodes_[top.id];
      if (node.closed || top.g > node.g) continue;
      node.closed = true;
      return true;
    }
    return false;
  }

  // The rotations, and the step ahead if its cell (and, on a diagonal, both cells it cuts
  // past) is free.
  void expand(const Pose& p, std::int64_t id, double g) {
    relax({p.cell, wrap_heading(p.heading + 1)}, id, g + options_.rotation_cost, Action::kRotateLeft);
    relax({p.cell, wrap_heading(p.heading - 1)}, id, g + options_.rotation_cost, Action::kRotateRight);
    const auto [dc, dr] = kSteps[static_cast<std::size_t>(p.heading)];
    const Cell next{p.cell.col + dc, p.cell.row + dr};
    const bool diagonal = dc != 0 && dr != 0;
    if (grid_.free(next) &&
        (!diagonal || (grid_.free({p.cell.col + dc, p.cell.row}) && grid_.free({p.cell.col, p.cell.row + dr})))) {
      relax({next, p.heading}, id, g + (diagonal ? options_.diagonal_move_cost : options_.straight_move_cost),
            Action::kMoveAhead);
    }
  }

  // The path from the start to state `id`, into result's states and actions.
  void trace(std::int64_t id, PlanResult& result) {
    for (std::int64_t i = id; i != -1; i = nodes_[i].parent) {
      result.states.push_back(pose_of(i));
      if (nodes_[i].parent != -1) result.actions.push_back(nodes_[i].via);
    }
    std::reverse(result.states.begin(), result.states.end());
    std::reverse(result.actions.begin(), result.actions.end());
  }

 private:
  // Lowest f first; among equal f the deeper node (larger g), which reaches the goal sooner
  // on the many ties of a uniform-cost grid; then the index, so results are deterministic.
  struct Worse {
    bool operator()(const Open& a, const Open& b) const {
      if (a.f != b.f) return a.f > b.f;
      if (a.g != b.g) return a.g < b.g;
      return a.id > b.id;
    }
  };

  void relax(const Pose& to, std::int64_t from, double g, Action via) {
    const std::int64_t id = state_index(width_, to);
    auto [it, inserted] = nodes_.try_emplace(id, Node{g, from, via, false});
    if (!inserted) {
      if (it->second.closed || it->second.g <= g) return;
      it->second = {g, from, via, false};
    }
    open_.push({g + heuristic_(to), g, id});
  }

  const OccupancyGrid& grid_;
  const PlannerOptions& options_;
  const std::function<double(const Pose&)>& heuristic_;
  const std::int64_t width_;
  std::unordered_map<std::int64_t, Node> nodes_;
  std::priority_queue<Open, std::vector<Open>, Worse> open_;
};

}  // namespace

const char* action_name(Action a) {
  switch (a) {
    case Action::kMoveAhead: return "MoveAhead";
    case Action::kRotateLeft: return "RotateLeft";
    case Action::kRotateRight: return "RotateRight";
  }
  return "?";
}

std::array<int, 2> heading_step(int heading) { return kSteps[static_cast<std::size_t>(wrap_heading(heading))]; }

double thor_rotation_y(int heading) {
  const int deg = (90 - 45 * wrap_heading(heading) + 360) % 360;
  return static_cast<double>(deg);
}

int heading_towards(std::array<double, 2> from, std::array<double, 2> to) {
  const double dx = to[0] - from[0], dz = to[1] - from[1];
  if (dx == 0 && dz == 0) return 0;
  const double sector = std::atan2(dz, dx) / (std::numbers::pi / 4);
  return wrap_heading(static_cast<int>(std::lround(sector)));
}

bool line_of_sight(const OccupancyGrid& grid, Cell from, Cell to) {
  // Integer Bresenham; the ends are skipped (the robot's own cell and the object's cell).
  int x = from.col, y = from.row;
  const int dx = std::abs(to.col - x), dy = -std::abs(to.row - y);
  const int sx = x < to.col ? 1 : -1, sy = y < to.row ? 1 : -1;
  int err = dx + dy;
  while (true) {
    if (x == to.col && y == to.row) return true;
    if (!(x == from.col && y == from.row) && !grid.free({x, y})) return false;
    const int e2 = 2 * err;
    if (e2 >= dy) {
      err += dy;
      x += sx;
    }
    if (e2 <= dx) {
      err += dx;
      y += sy;
    }
  }
}

std::vector<Pose> viewpoints(const OccupancyGrid& grid, std::array<double, 2> object_xz,
                             const ViewpointOptions& options) {
  const double d = options.max_distance_m;
  if (!std::isfinite(d) || d < 0) throw Error("viewpoints: max_distance_m must be a non-negative number");
  if (d / grid.resolution() > 1000) throw Error("viewpoints: max_distance_m spans more than 1000 cells");
  if (!std::isfinite(object_xz[0]) || !std::isfinite(object_xz[1]))
    throw Error("viewpoints: object position is not finite");
  const Cell object = grid.world_to_cell(object_xz[0], object_xz[1]);
  const Cell lo = grid.world_to_cell(object_xz[0] - d, object_xz[1] - d);
  const Cell hi = grid.world_to_cell(object_xz[0] + d, object_xz[1] + d);
  struct Candidate {
    double dist;
    Pose pose;
  };
  std::vector<Candidate> found;
  for (int row = std::max(lo.row, 0); row <= std::min(hi.row, grid.height() - 1); ++row) {
    for (int col = std::max(lo.col, 0); col <= std::min(hi.col, grid.width() - 1); ++col) {
      const Cell c{col, row};
      if (c == object || !grid.free(c)) continue;
      const auto center = grid.cell_center(c);
      const double dist = std::hypot(center[0] - object_xz[0], center[1] - object_xz[1]);
      if (dist > d + 1e-9) continue;
      if (options.require_line_of_sight && !line_of_sight(grid, c, object)) continue;
      found.push_back({dist, {c, heading_towards(center, object_xz)}});
    }
  }
  std::sort(found.begin(), found.end(), [](const Candidate& a, const Candidate& b) {
    if (a.dist != b.dist) return a.dist < b.dist;
    if (a.pose.cell.row != b.pose.cell.row) return a.pose.cell.row < b.pose.cell.row;
    return a.pose.cell.col < b.pose.cell.col;
  });
  std::vector<Pose> out;
  out.reserve(found.size());
  for (const auto& f : found) out.push_back(f.pose);
  return out;
}

GridPlanner::GridPlanner(const OccupancyGrid& grid, PlannerOptions options) : grid_(grid), options_(options) {}

PlanResult GridPlanner::plan(const Pose& start, const std::function<bool(const Pose&)>& goal) const {
  if (!goal) {
    PlanResult r;
    r.status = PlanResult::Status::kNoGoal;
    r.reason = "no goal predicate given";
    return r;
  }
  return search(start, goal, [](const Pose&) { return 0.0; });
}

PlanResult GridPlanner::plan(const Pose& start, const std::vector<Pose>& goals) const {
  std::vector<Pose> usable;
  for (const Pose& g : goals) {
    if (grid_.free(g.cell) && g.heading >= 0 && g.heading < kNumHeadings) usable.push_back(g);
  }
  if (usable.empty()) {
    PlanResult r;
    r.status = PlanResult::Status::kNoGoal;
    r.reason = goals.empty() ? "the goal set is empty"
                             : "none of the " + std::to_string(goals.size()) +
                                   " goal poses is on a free cell with a heading in 0..7";
    return r;
  }
  // Membership by state index (a set, so memory follows the goal count, not the map size).
  const std::int64_t width = grid_.width();
  auto index = [width](const Pose& p) { return state_index(width, p); };
  std::unordered_set<std::int64_t> is_goal;
  for (const Pose& g : usable) is_goal.insert(index(g));
  const double cs = options_.straight_move_cost, cd = options_.diagonal_move_cost, cr = options_.rotation_cost;
  // Fewest-cost moves to change the cell by (dx, dy) on an empty 8-connected grid: with
  // diagonals no cheaper than straight steps it is m diagonals plus (M - m) straight ones
  // (M, m the larger and smaller |delta|, a diagonal never worth more than two straight steps);
  // with cheaper diagonals every one of the >= M moves costs at least cd.
  auto move_bound = [cs, cd](int dx, int dy) {
    const int big = std::max(std::abs(dx), std::abs(dy)), small = std::min(std::abs(dx), std::abs(dy));
    if (cd >= cs) return cs * (big - small) + std::min(cd, 2 * cs) * small;
    return cd * big;
  };
  // The heuristic scans the goals, so very large goal sets fall back to the bounding box of
  // the goal cells (still a lower bound, just weaker).
  constexpr std::size_t kMaxScannedGoals = 512;
  std::function<double(const Pose&)> heuristic;
  if (usable.size() <= kMaxScannedGoals) {
    heuristic = [usable, move_bound, cr](const Pose& p) {
      double best = std::numeric_limits<double>::infinity();
      for (const Pose& g : usable) {
        best = std::min(best, move_bound(g.cell.col - p.cell.col, g.cell.row - p.cell.row) +
                                  cr * rotation_distance(p.heading, g.heading));
      }
      return best;
    };
  } else {
    Cell lo = usable[0].cell, hi = usable[0].cell;
    for (const Pose& g : usable) {
      lo = {std::min(lo.col, g.cell.col), std::min(lo.row, g.cell.row)};
      hi = {std::max(hi.col, g.cell.col), std::max(hi.row, g.cell.row)};
    }
    heuristic = [lo, hi, move_bound](const Pose& p) {
      const int dx = p.cell.col < lo.col ? lo.col - p.cell.col : (p.cell.col > hi.col ? p.cell.col - hi.col : 0);
      const int dy = p.cell.row < lo.row ? lo.row - p.cell.row : (p.cell.row > hi.row ? p.cell.row - hi.row : 0);
      return move_bound(dx, dy);
    };
  }
  return search(
      start, [&is_goal, &index](const Pose& p) { return is_goal.count(index(p)) != 0; }, heuristic);
}

PlanResult GridPlanner::plan_to_viewpoint(const Pose& start, std::array<double, 2> object_xz,
                                          const ViewpointOptions& options) const {
  const std::vector<Pose> goals = viewpoints(grid_, object_xz, options);
  if (goals.empty()) {
    PlanResult r;
    r.status = PlanResult::Status::kNoGoal;
    r.reason = "no free cell within " + std::to_string(options.max_distance_m) + " m of the object at (" +
               std::to_string(object_xz[0]) + ", " + std::to_string(object_xz[1]) + ")" +
               (options.require_line_of_sight ? " with line of sight" : "");
    return r;
  }
  return plan(start, goals);
}

PlanResult GridPlanner::search(const Pose& start, const std::function<bool(const Pose&)>& goal,
                               const std::function<double(const Pose&)>& heuristic) const {
  PlanResult result;
  if (reject_search(grid_, options_, start, result)) return result;
  PoseSearch search(grid_, options_, heuristic);
  search.seed(start);
  PoseSearch::Open top;
  while (search.pop(top)) {
    const Pose p = search.pose_of(top.id);
    if (goal(p)) {
      result.status = PlanResult::Status::kFound;
      result.cost = top.g;
      search.trace(top.id, result);
      return result;
    }
    if (result.expansions >= options_.max_expansions) {
      result.status = PlanResult::Status::kBudgetExhausted;
      result.reason = "gave up after " + std::to_string(result.expansions) + " expansions (max_expansions)";
      return result;
    }
    ++result.expansions;
    search.expand(p, top.id, top.g);
  }
  result.status = PlanResult::Status::kNoPath;
  result.reason = "no goal is reachable from start " + describe(start) + " (explored " +
                  std::to_string(result.expansions) + " poses)";
  return result;
}

}  // namespace gnnav::runtime
