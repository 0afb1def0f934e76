#include "gnnav/eval/area_priors.h"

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
#include "gnnav/names/vocabulary_match.h"
#include "gnnav/sim/thor_links.h"

namespace gnnav::eval {

double TypeScores::get(const std::string& target, const std::string& furniture) const {
  const auto it = scores_.find({target, furniture});
  const auto every = every_target_.find(furniture);
  return (it == scores_.end() ? 0.0 : it->second) + (every == every_target_.end() ? 0.0 : every->second);
}

double TypeScores::total(const std::string& furniture) const {
  const auto it = totals_.find(furniture);
  return it == totals_.end() ? 0.0 : it->second;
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
                                 const sim::CategoryOf& categories) {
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

std::map<std::string, TypeScores> TypeScores::in_domain(const std::vector<sim::ThorScene>& scenes) {
  std::map<std::string, TypeScores> out;
  for (const sim::ThorScene& scene : scenes) {
    TypeScores& table = out[sim::room_type_of(scene.name)];
    for (const sim::ThorObject& o : scene.objects) {
      if (!o.pickupable) continue;
      std::set<std::string> holders;  // each fixed type once per instance
      for (const auto& pid : o.parents)
        if (const int p = scene.find(pid); p >= 0) {
          const sim::ThorObject& holder = scene.objects[static_cast<size_t>(p)];
          if (sim::is_stationary(holder) && holder.type != "Floor") holders.insert(holder.type);
        }
      for (const auto& h : holders) table.add(o.type, h, 1.0);
    }
  }
  return out;
}

namespace {

// A permutation of 0..n-1 drawn from the seed: the order of ties, or a random order.
std::vector<int> random_order(size_t n, uint64_t seed) {
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  Rng rng(seed);
  for (size_t i = n; i > 1; --i) std::swap(order[i - 1], order[rng.below(i)]);
  return order;
}

// The known objects by the drive from `start` to a cell within the success distance of each
// with line of sight (nearest first; unreachable ones last, in scene order).
std::vector<int> by_drive(const PriorInputs& in) {
  const sim::SearchWorld& w = *in.world;
  const auto& g = w.grid();
  const auto at = [&](runtime::Cell c) {
    return static_cast<size_t>(c.row) * static_cast<size_t>(g.width()) + static_cast<size_t>(c.col);
  };
  std::vector<int> d(static_cast<size_t>(g.width()) * static_cast<size_t>(g.height()), -1);
  std::deque<runtime::Cell> queue;
  if (g.free(in.start)) queue.push_back(in.start), d[at(in.start)] = 0;
  while (!queue.empty()) {
    const runtime::Cell c = queue.front();
    queue.pop_front();
    for (int h = 0; h < runtime::kNumHeadings; ++h) {
      const runtime::Cell n = w.step({c, h}, runtime::Action::kMoveAhead).cell;
      if (d[at(n)] < 0) d[at(n)] = d[at(c)] + 1, queue.push_back(n);
    }
  }
  std::vector<std::pair<int, int>> cost;  // (drive, known index)
  for (size_t k = 0; k < in.known.size(); ++k) {
    int best = std::numeric_limits<int>::max();
    const auto p = w.xz(in.known[k]);
    const runtime::Cell oc = w.cell_of(in.known[k]);
    for (int r = 0; r < g.height(); ++r)
      for (int c = 0; c < g.width(); ++c) {
        const auto cc = g.cell_center({c, r});
        if (d[at({c, r})] >= 0 && std::hypot(cc[0] - p[0], cc[1] - p[1]) <= w.options().success_distance_m &&
            w.line_of_sight({c, r}, oc))
          best = std::min(best, d[at({c, r})]);
      }
    cost.emplace_back(best, static_cast<int>(k));
  }
  std::stable_sort(cost.begin(), cost.end());
  std::vector<int> out;
  for (const auto& [drive, k] : cost) out.push_back(k);
  return out;
}

std::vector<double> type_scores(const PriorInputs& in, const TypeScores& table) {
  std::vector<double> s;
  for (int i : in.known) s.push_back(table.get(in.target, in.world->scene().objects[static_cast<size_t>(i)].type));
  return s;
}

// How often anything sits on each known object's type, whatever the target.
std::vector<double> popularity(const PriorInputs& in, const TypeScores& table) {
  std::vector<double> s;
  for (int i : in.known) s.push_back(table.total(in.world->scene().objects[static_cast<size_t>(i)].type));
  return s;
}

// 1 for a known object that holds a visible instance of the target (among its
// parentReceptacles), else 0.
std::vector<double> truth_scores(const PriorInputs& in) {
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

// The model's prior over the known objects, in known order (the map's order too).
std::unique_ptr<runtime::AreaPrior> model_prior(const PriorInputs& in, bool update) {
  const auto t = in.categories->find(in.target);
  if (t == in.categories->end() || t->second < 0)
    throw Error("area prior: the target " + in.target + " does not map onto the model");
  auto prior = std::make_unique<runtime::ModelPrior>(
      *in.model, sim::known_objects_of(*in.world, in.known, *in.categories), t->second, update);
  if (in.rooms) prior->use_rooms(*in.rooms, in.target);
  return prior;
}

// Shares halving along `order` (its first area first), floored at `floor` of the first's: with
// 0 the order alone decides; with 1% it decides the first seven areas, and the rest tie.
std::unique_ptr<runtime::AreaPrior> ordered_prior(const std::vector<int>& order, double floor) {
  std::vector<double> s(order.size());
  for (size_t i = 0; i < order.size(); ++i) s[static_cast<size_t>(order[i])] = std::ldexp(1.0, -static_cast<int>(i));
  return std::make_unique<runtime::FixedPrior>(std::move(s), order, floor);
}

// The random order `ties` with the known objects of the target's rooms (those holding a
// visible instance of it) moved to the front, keeping their order.
std::vector<int> true_rooms_first(const PriorInputs& in, std::vector<int> ties) {
  const sim::SearchWorld& w = *in.world;
  std::set<std::string> rooms;
  for (int t : w.objects_of_type(in.target))
    if (!w.hidden(t)) rooms.insert(w.room_type_of_object(t));
  std::stable_partition(ties.begin(), ties.end(), [&](int k) {
    return rooms.count(w.room_type_of_object(in.known[static_cast<size_t>(k)])) > 0;
  });
  return ties;
}

}  // namespace

const std::vector<std::string>& area_priors() {
  static const std::vector<std::string> names = {"gnn",     "gnn-prior", "gnn-noupdate", "shuffle",
                                                 "nearest", "vg-count",  "vg-support",   "popular",
                                                 "oracle",  "truth",     "room-first"};
  return names;
}

std::unique_ptr<runtime::AreaPrior> make_area_prior(const std::string& name, const PriorInputs& in) {
  if (!in.world || !in.categories) throw Error("area prior: no world or categories given");
  const std::vector<int> ties = random_order(in.known.size(), in.seed ^ 0x9e3779b97f4a7c15ULL);
  if (name == "gnn" || name == "gnn-prior" || name == "gnn-noupdate") {
    if (!in.model) throw Error("area prior " + name + ": no model given");
    return model_prior(in, name != "gnn-noupdate");
  }
  if (name == "shuffle") return ordered_prior(ties, 0.01);  // a random order, its first area first, whatever the drive
  if (name == "room-first") return ordered_prior(true_rooms_first(in, ties), 0.0);
  if (name == "nearest")
    return std::make_unique<runtime::FixedPrior>(std::vector<double>(in.known.size(), 1.0), by_drive(in));
  const TypeScores* table = name == "vg-count"     ? in.vg_counts
                            : name == "vg-support" ? in.vg_support
                            : name == "oracle"     ? in.in_domain
                                                   : nullptr;
  if (name == "vg-count" || name == "vg-support" || name == "oracle") {
    if (!table) throw Error("area prior " + name + ": no score table given");
    return std::make_unique<runtime::FixedPrior>(type_scores(in, *table), ties);
  }
  if (name == "popular") {
    if (!in.in_domain) throw Error("area prior popular: no in-domain table given");
    return std::make_unique<runtime::FixedPrior>(popularity(in, *in.in_domain), ties);
  }
  if (name == "truth") return std::make_unique<runtime::FixedPrior>(truth_scores(in), ties);
  throw Error("area prior: unknown prior \"" + name + "\"");
}

runtime::SearcherOptions searcher_options_for(const std::string& name, runtime::SearcherOptions base) {
  if (name == "gnn-prior" || name == "shuffle" || name == "room-first") base.weigh_drive = false;
  return base;
}

}  // namespace gnnav::eval
