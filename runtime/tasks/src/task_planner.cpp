#include "gnnav/runtime/task_planner.h"

#include <algorithm>
#include <deque>
#include <functional>
#include <map>
#include <set>
#include <unordered_map>

#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"

namespace gnnav::runtime {

std::string PlanStep::str() const {
  std::string s = "(" + action;
  for (const auto& a : args) s += " " + a;
  return s + ")";
}

namespace {

using pddl::Atom;
using pddl::Formula;

// A ground formula over atom ids; constants fold away.
struct Ground {
  enum class Kind { kTrue, kFalse, kAtom, kNot, kAnd, kOr } kind = Kind::kTrue;
  int atom = -1;
  std::vector<Ground> children;
};

using State = std::vector<uint64_t>;

bool holds(const State& s, int atom) { return (s[static_cast<size_t>(atom) / 64] >> (atom % 64)) & 1u; }

bool eval(const Ground& g, const State& s) {
  switch (g.kind) {
    case Ground::Kind::kTrue:
      return true;
    case Ground::Kind::kFalse:
      return false;
    case Ground::Kind::kAtom:
      return holds(s, g.atom);
    case Ground::Kind::kNot:
      return !eval(g.children[0], s);
    case Ground::Kind::kAnd:
      for (const auto& c : g.children)
        if (!eval(c, s)) return false;
      return true;
    case Ground::Kind::kOr:
      for (const auto& c : g.children)
        if (eval(c, s)) return true;
      return false;
  }
  return false;
}

struct StateHash {
  size_t operator()(const State& s) const {
    return static_cast<size_t>(
        fnv1a64(std::string_view(reinterpret_cast<const char*>(s.data()), s.size() * sizeof(uint64_t))));
  }
};

struct GroundAction {
  const pddl::Action* action;
  std::vector<std::string> args;
  Ground pre;
  std::vector<int> add, del;
};

}  // namespace

TaskPlan plan_task(const pddl::Domain& d, const pddl::Problem& p, const TaskPlannerOptions& options) {
  TaskPlan out;
  // Predicates that no action changes: their truth is the initial state's, for good.
  std::set<std::string> changing;
  for (const auto& a : d.actions) {
    for (const auto& x : a.add) changing.insert(x.predicate);
    for (const auto& x : a.del) changing.insert(x.predicate);
  }
  std::map<std::pair<std::string, std::vector<std::string>>, int> ids;
  auto id_of = [&](const std::string& pred, const std::vector<std::string>& args) {
    const auto [it, fresh] = ids.emplace(std::make_pair(pred, args), static_cast<int>(ids.size()));
    return it->second;
  };
  std::set<std::pair<std::string, std::vector<std::string>>> init([&] {
    std::set<std::pair<std::string, std::vector<std::string>>> s;
    for (const auto& a : p.init) s.insert({a.predicate, a.args});
    return s;
  }());
  auto bind = [](const Atom& a, const std::map<std::string, std::string>& b) {
    std::vector<std::string> args;
    for (const auto& x : a.args) args.push_back(x[0] == '?' ? b.at(x) : x);
    return args;
  };
  std::function<Ground(const Formula&, const std::map<std::string, std::string>&)> ground = [&](const Formula& f,
                                                                                                const auto& b) {
    Ground g;
    switch (f.kind) {
      case Formula::Kind::kAtom: {
        const auto args = bind(f.atom, b);
        if (!changing.count(f.atom.predicate)) {
          g.kind = init.count({f.atom.predicate, args}) ? Ground::Kind::kTrue : Ground::Kind::kFalse;
        } else {
          g.kind = Ground::Kind::kAtom;
          g.atom = id_of(f.atom.predicate, args);
        }
        return g;
      }
      case Formula::Kind::kNot: {
        Ground c = ground(f.children[0], b);
        if (c.kind == Ground::Kind::kTrue)
          g.kind = Ground::Kind::kFalse;
        else if (c.kind == Ground::Kind::kFalse)
          g.kind = Ground::Kind::kTrue;
        else
          g.kind = Ground::Kind::kNot, g.children.push_back(std::move(c));
        return g;
      }
      case Formula::Kind::kAnd:
      case Formula::Kind::kOr: {
        const bool is_and = f.kind == Formula::Kind::kAnd;
        g.kind = is_and ? Ground::Kind::kAnd : Ground::Kind::kOr;
        for (const auto& c : f.children) {
          Ground x = ground(c, b);
          if (x.kind == (is_and ? Ground::Kind::kTrue : Ground::Kind::kFalse)) continue;  // neutral
          if (x.kind == (is_and ? Ground::Kind::kFalse : Ground::Kind::kTrue)) return x;  // absorbing
          g.children.push_back(std::move(x));
        }
        if (g.children.empty()) g.kind = is_and ? Ground::Kind::kTrue : Ground::Kind::kFalse;
        return g;
      }
    }
    return g;
  };
  // Ground every action over the objects of matching types.
  std::vector<GroundAction> actions;
  for (const auto& a : d.actions) {
    std::vector<std::vector<std::string>> choices;
    for (const auto& par : a.parameters) {
      std::vector<std::string> c;
      for (const auto& o : p.objects)
        if (d.is_subtype(o.type, par.type)) c.push_back(o.name);
      choices.push_back(std::move(c));
    }
    std::vector<size_t> pick(choices.size(), 0);
    const bool none = std::any_of(choices.begin(), choices.end(), [](const auto& c) { return c.empty(); });
    while (!none) {
      std::map<std::string, std::string> b;
      std::vector<std::string> args;
      for (size_t i = 0; i < choices.size(); ++i) {
        b[a.parameters[i].name] = choices[i][pick[i]];
        args.push_back(choices[i][pick[i]]);
      }
      Ground pre = ground(a.precondition, b);
      if (pre.kind != Ground::Kind::kFalse) {
        GroundAction ga{&a, args, std::move(pre), {}, {}};
        for (const auto& x : a.add) ga.add.push_back(id_of(x.predicate, bind(x, b)));
        for (const auto& x : a.del) ga.del.push_back(id_of(x.predicate, bind(x, b)));
        actions.push_back(std::move(ga));
      }
      size_t i = 0;
      for (; i < pick.size(); ++i) {
        if (++pick[i] < choices[i].size()) break;
        pick[i] = 0;
      }
      if (i == pick.size()) break;
    }
    if (actions.size() > 1'000'000)
      throw Error("planner: more than a million ground actions; the problem has too many objects");
  }
  out.ground_actions = actions.size();
  const Ground goal = ground(p.goal, {});
  const size_t words = (ids.size() + 63) / 64 + 1;
  State start(words, 0);
  for (const auto& a : p.init)
    if (changing.count(a.predicate)) {
      const int id = id_of(a.predicate, a.args);
      if (static_cast<size_t>(id) / 64 >= start.size()) start.resize(static_cast<size_t>(id) / 64 + 1, 0);
      start[static_cast<size_t>(id) / 64] |= uint64_t{1} << (id % 64);
    }
  start.resize(std::max(start.size(), (ids.size() + 63) / 64 + 1), 0);

  // Breadth-first search; each stored state remembers its parent and the action that made it.
  std::vector<State> states{start};
  std::vector<std::pair<int, int>> parent{{-1, -1}};
  std::unordered_map<State, int, StateHash> index{{start, 0}};
  std::deque<int> open{0};
  while (!open.empty()) {
    const int si = open.front();
    open.pop_front();
    if (eval(goal, states[static_cast<size_t>(si)])) {
      for (int at = si; parent[static_cast<size_t>(at)].first >= 0; at = parent[static_cast<size_t>(at)].first) {
        const auto& ga = actions[static_cast<size_t>(parent[static_cast<size_t>(at)].second)];
        out.steps.push_back({ga.action->name, ga.args});
      }
      std::reverse(out.steps.begin(), out.steps.end());
      out.status = TaskPlan::Status::kFound;
      out.states = states.size();
      return out;
    }
    for (size_t ai = 0; ai < actions.size(); ++ai) {
      const auto& ga = actions[ai];
      if (!eval(ga.pre, states[static_cast<size_t>(si)])) continue;
      State next = states[static_cast<size_t>(si)];
      for (int x : ga.del) next[static_cast<size_t>(x) / 64] &= ~(uint64_t{1} << (x % 64));
      for (int x : ga.add) next[static_cast<size_t>(x) / 64] |= uint64_t{1} << (x % 64);
      if (index.count(next)) continue;
      if (states.size() >= options.max_states) {
        out.status = TaskPlan::Status::kLimit;
        out.states = states.size();
        out.reason =
            "gave up after " + std::to_string(states.size()) + " states (raise the limit or give fewer objects)";
        return out;
      }
      index.emplace(next, static_cast<int>(states.size()));
      states.push_back(std::move(next));
      parent.emplace_back(si, static_cast<int>(ai));
      open.push_back(static_cast<int>(states.size()) - 1);
    }
  }
  out.status = TaskPlan::Status::kUnsolvable;
  out.states = states.size();
  out.reason = "no plan: every one of the " + std::to_string(states.size()) + " reachable states misses the goal";
  return out;
}

}  // namespace gnnav::runtime
