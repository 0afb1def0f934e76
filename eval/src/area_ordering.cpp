#include "gnnav/eval/area_ordering.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <numeric>
#include <optional>
#include <set>

#include "gnnav/common/error.h"
#include "gnnav/common/random.h"
#include "gnnav/dataset/predicates.h"
#include "gnnav/eval/thor_links.h"
#include "gnnav/names/vocabulary_match.h"

namespace gnnav::eval {

double TypeScores::get(const std::string& target, const std::string& furniture) const {
  const auto it = scores_.find({target, furniture});
  const auto every = every_target_.find(furniture);
  return (it == scores_.end() ? 0.0 : it->second) + (every == every_target_.end() ? 0.0 : every->second);
}

TypeScores TypeScores::vg_support(const dataset::CountTable& table, const std::vector<std::string>& types,
                                  const std::unordered_map<std::string, std::string>* senses,
                                  std::map<std::string, std::string>* matches) {
  if (!table.has_predicate)
    throw Error("vg-support: the count table has no predicate column (it needs subject, predicate, object, count)");
  const dataset::PredicateNormalizer predicates(nullptr);
  std::set<std::string> support;
  for (std::string_view p : dataset::default_support_predicates()) support.insert(predicates.canonical(p));
  std::vector<char> is_support(table.predicates.size());
  for (uint32_t p = 0; p < table.predicates.size(); ++p)
    is_support[p] = support.count(predicates.canonical(table.predicates.str(p))) > 0;
  std::vector<uint64_t> held(table.names.size(), 0);  // per object name: relationships holding something
  for (const dataset::CountRow& r : table.rows)
    if (r.predicate < is_support.size() && is_support[r.predicate]) held[r.object] += r.count;
  std::vector<std::string> holders;
  std::map<std::string, uint64_t> by_name;
  for (uint32_t n = 0; n < table.names.size(); ++n)
    if (held[n] > 0) holders.emplace_back(table.names.str(n)), by_name[holders.back()] = held[n];
  const names::NameNormalizer normalizer(nullptr, {});
  names::VocabularyMatcher::Options mo;
  mo.senses = senses;
  const names::VocabularyMatcher matcher(holders, normalizer, mo);
  TypeScores out;
  for (const std::string& type : types) {
    const names::VocabularyMatch m = matcher.match(type);
    if (matches) (*matches)[type] = m.name.empty() ? "(none)" : m.name + " (" + names::match_name(m.how) + ")";
    if (!m.name.empty()) out.add_for_every_target(type, static_cast<double>(by_name[m.name]));
  }
  return out;
}

TypeScores TypeScores::vg_counts(const dataset::CooccurrenceGraph& graph, const runtime::RuntimeModel& model,
                                 const CategoryOf& categories) {
  // Each type's node in the count graph, by the name of its model category.
  std::vector<std::pair<std::string, uint32_t>> nodes;
  for (const auto& [type, category] : categories) {
    if (category < 0 || category >= static_cast<int32_t>(model.vocabulary().size())) continue;
    if (const auto node = graph.find_category(model.vocabulary()[static_cast<size_t>(category)]))
      nodes.emplace_back(type, *node);
  }
  TypeScores out;
  for (const auto& [a, u] : nodes)
    for (const auto& [b, v] : nodes)
      if (u != v)
        if (const auto e = graph.find_edge(std::min(u, v), std::max(u, v)))
          out.add(a, b, static_cast<double>(graph.edge_total(*e)));
  return out;
}

std::map<std::string, TypeScores> TypeScores::in_domain(const std::vector<ThorScene>& scenes) {
  std::map<std::string, TypeScores> out;
  for (const ThorScene& scene : scenes) {
    TypeScores& table = out[room_type_of(scene.name)];
    for (const ThorObject& o : scene.objects) {
      if (!o.pickupable) continue;
      std::set<std::string> holders;  // each fixed type once per instance
      for (const auto& pid : o.parents)
        if (const int p = scene.find(pid); p >= 0) {
          const ThorObject& holder = scene.objects[static_cast<size_t>(p)];
          if (is_stationary(holder) && holder.type != "Floor") holders.insert(holder.type);
        }
      for (const auto& h : holders) table.add(o.type, h, 1.0);
    }
  }
  return out;
}

namespace {

// A permutation of 0..n-1 drawn from the seed: rank[k] is k's place in the random order.
std::vector<int> random_ranks(size_t n, uint64_t seed) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  Rng rng(seed);
  for (size_t i = n; i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
  std::vector<int> rank(n);
  for (size_t i = 0; i < n; ++i) rank[static_cast<size_t>(order[i])] = static_cast<int>(i);
  return rank;
}

// Drive steps (grid moves) from a cell to a viewpoint of each known object: a free cell within
// the success distance of it with line of sight.
class DriveCosts {
 public:
  DriveCosts(const SearchWorld& world, const std::vector<int>& known) : world_(world) {
    const auto& g = world.grid();
    for (int object : known) {
      std::vector<size_t> cells;
      const auto p = world.xz(object);
      const runtime::Cell oc = g.world_to_cell(p[0], p[1]);
      for (int r = 0; r < g.height(); ++r)
        for (int c = 0; c < g.width(); ++c) {
          const runtime::Cell cell{c, r};
          const auto cc = g.cell_center(cell);
          if (g.free(cell) && std::hypot(cc[0] - p[0], cc[1] - p[1]) <= world.options().success_distance_m &&
              world.line_of_sight(cell, oc))
            cells.push_back(static_cast<size_t>(r) * static_cast<size_t>(g.width()) + static_cast<size_t>(c));
        }
      view_cells_.push_back(std::move(cells));
    }
  }
  // Per known object, the fewest moves to one of its viewpoints (kUnreachable when none).
  std::vector<int> from(runtime::Cell robot) const {
    const std::vector<int> d = drive_steps(robot);
    std::vector<int> out(view_cells_.size(), kUnreachable);
    for (size_t k = 0; k < view_cells_.size(); ++k)
      for (size_t c : view_cells_[k])
        if (d[c] >= 0) out[k] = std::min(out[k], d[c]);
    return out;
  }
  static constexpr int kUnreachable = 1 << 20;

 private:
  std::vector<int> drive_steps(runtime::Cell from) const {
    const auto& g = world_.grid();
    const auto at = [&](runtime::Cell c) {
      return static_cast<size_t>(c.row) * static_cast<size_t>(g.width()) + static_cast<size_t>(c.col);
    };
    std::vector<int> d(static_cast<size_t>(g.width()) * static_cast<size_t>(g.height()), -1);
    if (!g.free(from)) return d;
    std::deque<runtime::Cell> queue{from};
    d[at(from)] = 0;
    while (!queue.empty()) {
      const runtime::Cell c = queue.front();
      queue.pop_front();
      for (int h = 0; h < runtime::kNumHeadings; ++h) {
        const runtime::Cell n = world_.step({c, h}, runtime::Action::kMoveAhead).cell;
        if (d[at(n)] >= 0) continue;
        d[at(n)] = d[at(c)] + 1;
        queue.push_back(n);
      }
    }
    return d;
  }

  const SearchWorld& world_;
  std::vector<std::vector<size_t>> view_cells_;
};

// Fixed scores per known object, highest first; ties (and an all-equal table: shuffle) in a
// random order drawn from the seed.
class ScoreOrdering : public AreaOrdering {
 public:
  ScoreOrdering(std::vector<double> scores, uint64_t seed)
      : scores_(std::move(scores)), rank_(random_ranks(scores_.size(), seed)), given_(scores_.size(), 0) {
    order_.resize(scores_.size());
    std::iota(order_.begin(), order_.end(), 0);
    std::sort(order_.begin(), order_.end(), [&](int a, int b) {
      const double sa = scores_[static_cast<size_t>(a)], sb = scores_[static_cast<size_t>(b)];
      return sa != sb ? sa > sb : rank_[static_cast<size_t>(a)] < rank_[static_cast<size_t>(b)];
    });
  }
  int next(runtime::Cell) override {
    for (int k : order_)
      if (!given_[static_cast<size_t>(k)]) {
        given_[static_cast<size_t>(k)] = 1;
        return k;
      }
    return -1;
  }
  std::vector<AreaScore> ranking() const override {
    const double top = scores_.empty() ? 0.0 : std::max(1e-12, *std::max_element(scores_.begin(), scores_.end()));
    std::vector<AreaScore> out;
    for (int k : order_) out.push_back({k, scores_[static_cast<size_t>(k)] / top, {}});
    return out;
  }

 private:
  std::vector<double> scores_;
  std::vector<int> rank_, order_;
  std::vector<char> given_;
};

// The unvisited object with the shortest drive from wherever the robot is when it asks.
class NearestOrdering : public AreaOrdering {
 public:
  NearestOrdering(const SearchWorld& world, const std::vector<int>& known)
      : costs_(world, known), given_(known.size(), 0) {}
  int next(runtime::Cell robot) override {
    const std::vector<int> d = costs_.from(robot);
    last_.clear();
    for (size_t k = 0; k < given_.size(); ++k)
      if (!given_[k]) last_.emplace_back(static_cast<int>(k), d[k]);
    std::stable_sort(last_.begin(), last_.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
    if (last_.empty()) return -1;
    given_[static_cast<size_t>(last_.front().first)] = 1;
    return last_.front().first;
  }
  std::vector<AreaScore> ranking() const override {
    std::vector<AreaScore> out;
    for (const auto& [k, steps] : last_) out.push_back({k, 1.0 / (1.0 + steps), {}});
    return out;
  }

 private:
  DriveCosts costs_;
  std::vector<char> given_;
  std::vector<std::pair<int, int>> last_;  // the last ranking: (known index, drive steps)
};

// The runtime's search session over the known objects (ids 0..known-1 in the scene graph).
class ModelOrdering : public AreaOrdering {
 public:
  ModelOrdering(const OrderingInputs& in, bool update, bool cost_aware)
      : update_(update), known_(static_cast<int>(in.known.size())) {
    if (cost_aware) costs_.emplace(*in.world, in.known);
    const auto& objects = in.world->scene().objects;
    runtime::SceneGraph graph;
    std::vector<int> id_of(objects.size(), -1);
    for (int i : in.known) {
      const ThorObject& o = objects[static_cast<size_t>(i)];
      runtime::SceneObject so;
      so.label = o.type;
      const auto c = in.categories->find(o.type);
      so.category = c == in.categories->end() ? -1 : c->second;
      so.position = o.position;
      so.stationary = true;
      so.parent = o.parent >= 0 ? id_of[static_cast<size_t>(o.parent)] : -1;
      so.key = o.id;
      id_of[static_cast<size_t>(i)] = graph.add(so);
    }
    const auto t = in.categories->find(in.target);
    if (t == in.categories->end() || t->second < 0)
      throw Error("area ordering: the target " + in.target + " does not map onto the model");
    runtime::SearchOptions so;
    so.max_steps = 1 << 30;
    so.look_cost = in.look_cost;
    session_.emplace(*in.model, std::move(graph), t->second, so);
    if (in.memory) session_->use_memory(*in.memory, in.target, in.memory_day);
  }
  int next(runtime::Cell robot) override {
    std::optional<runtime::Ranked> area;
    if (!costs_) {
      area = session_->next_area();
    } else {
      // Drive steps to every known object (scene ids 0..known-1); detected furniture takes the mean.
      cost_.clear();
      for (int d : costs_->from(robot)) cost_.push_back(d >= DriveCosts::kUnreachable ? 1e6 : static_cast<double>(d));
      area = session_->next_area(cost_);
    }
    spot_.reset();
    if (area && area->remembered) spot_ = std::array<double, 2>{area->remembered->x(), area->remembered->z()};
    return area ? area->object : -1;
  }
  std::optional<std::array<double, 2>> spot() const override { return spot_; }
  void observe(const std::vector<runtime::Detection>& detections) override {
    if (update_ && !detections.empty()) session_->observe(detections);
  }
  std::vector<AreaScore> ranking() const override {
    std::vector<AreaScore> out;
    for (const auto& r : session_->ranking()) {
      AreaScore a{r.object, r.share, {}};
      for (const auto& n : r.because)
        if (n.object < known_) a.because.push_back(n.object);  // detected objects have no known index
      out.push_back(std::move(a));
    }
    return out;
  }

 private:
  bool update_;
  int known_;  // scene-graph ids below this are the known objects, in order
  std::optional<runtime::SearchSession> session_;
  std::optional<DriveCosts> costs_;  // gnn: the drive to each known object, for expected progress per step
  std::vector<double> cost_;
  std::optional<std::array<double, 2>> spot_;  // where memory last found the target at the last area
};

std::vector<double> type_scores(const OrderingInputs& in, const TypeScores& table) {
  std::vector<double> s;
  for (int i : in.known) s.push_back(table.get(in.target, in.world->scene().objects[static_cast<size_t>(i)].type));
  return s;
}

// 1 for a known object that holds a visible instance of the target (among its
// parentReceptacles), else 0.
std::vector<double> truth_scores(const OrderingInputs& in) {
  const auto& objects = in.world->scene().objects;
  std::vector<double> s;
  for (int i : in.known) {
    double holds = 0;
    for (int t : in.world->objects_of_type(in.target))
      if (!in.world->hidden(t))
        for (const auto& p : objects[static_cast<size_t>(t)].parents)
          holds = std::max(holds, p == objects[static_cast<size_t>(i)].id ? 1.0 : 0.0);
    s.push_back(holds);
  }
  return s;
}

}  // namespace

const std::vector<std::string>& area_orderings() {
  static const std::vector<std::string> names = {"gnn",      "gnn-prior",  "gnn-noupdate", "shuffle", "nearest",
                                                 "vg-count", "vg-support", "oracle",       "truth"};
  return names;
}

std::unique_ptr<AreaOrdering> make_ordering(const std::string& name, const OrderingInputs& in) {
  if (!in.world || !in.categories) throw Error("area ordering: no world or categories given");
  const uint64_t tie_seed = in.seed ^ 0x9e3779b97f4a7c15ULL;
  if (name == "gnn" || name == "gnn-prior" || name == "gnn-noupdate") {
    if (!in.model) throw Error("area ordering " + name + ": no model given");
    return std::make_unique<ModelOrdering>(in, name != "gnn-noupdate", name == "gnn" && !in.prior_only);
  }
  if (name == "shuffle") return std::make_unique<ScoreOrdering>(std::vector<double>(in.known.size(), 0.0), tie_seed);
  if (name == "nearest") return std::make_unique<NearestOrdering>(*in.world, in.known);
  if (name == "vg-count") {
    if (!in.vg_counts) throw Error("area ordering vg-count: no VG counts given");
    return std::make_unique<ScoreOrdering>(type_scores(in, *in.vg_counts), tie_seed);
  }
  if (name == "vg-support") {
    if (!in.vg_support) throw Error("area ordering vg-support: no VG support table given");
    return std::make_unique<ScoreOrdering>(type_scores(in, *in.vg_support), tie_seed);
  }
  if (name == "oracle") {
    if (!in.in_domain) throw Error("area ordering oracle: no in-domain table given");
    return std::make_unique<ScoreOrdering>(type_scores(in, *in.in_domain), tie_seed);
  }
  if (name == "truth") return std::make_unique<ScoreOrdering>(truth_scores(in), tie_seed);
  throw Error("area ordering: unknown ordering \"" + name + "\"");
}

}  // namespace gnnav::eval
