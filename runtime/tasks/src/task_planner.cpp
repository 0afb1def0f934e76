#include "gnnav/runtime/task_planner.h"

#include <algorithm>
#include <deque>
#include <map>
#include <set>
#include <unordered_map>

#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/runtime/pddl_state.h"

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
    case Ground::Kind::kTrue: return true;
    case Ground::Kind::kFalse: return false;
    case Ground::Kind::kAtom: return holds(s, g.atom);
    case Ground::Kind::kNot: return !eval(g.children[0], s);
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

// Grounds the domain's formulas on the problem's objects: atoms get dense ids, and atoms of
// predicates no action changes fold to the initial state's truth, for good.
class Grounder {
 public:
  Grounder(const pddl::Domain& d, const pddl::Problem& p) {
    for (const auto& a : d.actions) {
      for (const auto& x : a.add) changing_.insert(x.predicate);
      for (const auto& x : a.del) changing_.insert(x.predicate);
    }
    for (const auto& a : p.init) init_.insert(a);
  }
  int id_of(const Atom& a) { return ids_.emplace(a, static_cast<int>(ids_.size())).first->second; }
  size_t atoms() const { return ids_.size(); }
  bool changes(const std::string& predicate) const { return changing_.count(predicate) > 0; }
  Ground ground(const Formula& f, const pddl::Binding& b) {
    switch (f.kind) {
      case Formula::Kind::kAtom: return ground_atom(pddl::bind(f.atom, b));
      case Formula::Kind::kNot: return negation(ground(f.children[0], b));
      case Formula::Kind::kAnd:
      case Formula::Kind::kOr: return junction(f, b);
    }
    return {};
  }

 private:
  Ground ground_atom(const Atom& a) {
    Ground g;
    if (!changes(a.predicate)) {
      g.kind = init_.count(a) ? Ground::Kind::kTrue : Ground::Kind::kFalse;
    } else {
      g.kind = Ground::Kind::kAtom;
      g.atom = id_of(a);
    }
    return g;
  }
  static Ground negation(Ground c) {
    Ground g;
    if (c.kind == Ground::Kind::kTrue)
      g.kind = Ground::Kind::kFalse;
    else if (c.kind == Ground::Kind::kFalse)
      g.kind = Ground::Kind::kTrue;
    else
      g.kind = Ground::Kind::kNot, g.children.push_back(std::move(c));
    return g;
  }
  Ground junction(const Formula& f, const pddl::Binding& b) {
    const bool is_and = f.kind == Formula::Kind::kAnd;
    Ground g;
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
  std::set<std::string> changing_;
  std::map<Atom, int> ids_;
  std::set<Atom> init_;
};

// Every binding of the action's parameters to the objects of matching types whose precondition
// is not false from the start.
void ground_bindings(const pddl::Domain& d, const pddl::Problem& p, const pddl::Action& a, Grounder& g,
                     std::vector<GroundAction>& out) {
  std::vector<std::vector<std::string>> choices;
  for (const auto& par : a.parameters) {
    std::vector<std::string> c;
    for (const auto& o : p.objects)
      if (d.is_subtype(o.type, par.type)) c.push_back(o.name);
    choices.push_back(std::move(c));
  }
  if (std::any_of(choices.begin(), choices.end(), [](const auto& c) { return c.empty(); })) return;
  std::vector<size_t> pick(choices.size(), 0);
  while (true) {
    pddl::Binding b;
    std::vector<std::string> args;
    for (size_t i = 0; i < choices.size(); ++i) {
      b[a.parameters[i].name] = choices[i][pick[i]];
      args.push_back(choices[i][pick[i]]);
    }
    Ground pre = g.ground(a.precondition, b);
    if (pre.kind != Ground::Kind::kFalse) {
      GroundAction ga{&a, args, std::move(pre), {}, {}};
      for (const auto& x : a.add) ga.add.push_back(g.id_of(pddl::bind(x, b)));
      for (const auto& x : a.del) ga.del.push_back(g.id_of(pddl::bind(x, b)));
      out.push_back(std::move(ga));
    }
    size_t i = 0;
    for (; i < pick.size(); ++i) {
      if (++pick[i] < choices[i].size()) break;
      pick[i] = 0;
    }
    if (i == pick.size()) return;
  }
}

std::vector<GroundAction> ground_all(const pddl::Domain& d, const pddl::Problem& p, Grounder& g) {
  std::vector<GroundAction> actions;
  for (const auto& a : d.actions) {
    ground_bindings(d, p, a, g, actions);
    if (actions.size() > 1'000'000)
      throw Error("planner: more than a million ground actions; the problem has too many objects");
  }
  return actions;
}

// The initial state's changing atoms, in words wide enough for every atom grounded so far.
State initial_state(const pddl::Problem& p, Grounder& g) {
  State start((g.atoms() + 63) / 64 + 1, 0);
  for (const auto& a : p.init)
    if (g.changes(a.predicate)) {
      const int id = g.id_of(a);
      if (static_cast<size_t>(id) / 64 >= start.size()) start.resize(static_cast<size_t>(id) / 64 + 1, 0);
      start[static_cast<size_t>(id) / 64] |= uint64_t{1} << (id % 64);
    }
  start.resize(std::max(start.size(), (g.atoms() + 63) / 64 + 1), 0);
  return start;
}

// Breadth-first search; each stored state remembers its parent and the action that made it.
class BreadthFirst {
 public:
  BreadthFirst(const std::vector<GroundAction>& actions, const Ground& goal, State start)
      : actions_(actions), goal_(goal), states_{start}, parent_{{-1, -1}}, index_{{std::move(start), 0}} {}

  void run(const TaskPlannerOptions& options, TaskPlan& out) {
    std::deque<int> open{0};
    while (!open.empty()) {
      const int si = open.front();
      open.pop_front();
      if (eval(goal_, states_[static_cast<size_t>(si)])) return found(si, out);
      for (size_t ai = 0; ai < actions_.size(); ++ai) {
        State next;
        if (!successor(si, actions_[ai], next)) continue;
        if (states_.size() >= options.max_states) return give_up(out);
        index_.emplace(next, static_cast<int>(states_.size()));
        states_.push_back(std::move(next));
        parent_.emplace_back(si, static_cast<int>(ai));
        open.push_back(static_cast<int>(states_.size()) - 1);
      }
    }
    out.status = TaskPlan::Status::kUnsolvable;
    out.states = states_.size();
    out.reason = "no plan: every one of the " + std::to_string(states_.size()) + " reachable states misses the goal";
  }

 private:
  // The state the action leads to from state `si`, if it applies there and leads somewhere new.
  bool successor(int si, const GroundAction& ga, State& next) const {
    if (!eval(ga.pre, states_[static_cast<size_t>(si)])) return false;
    next = states_[static_cast<size_t>(si)];
    for (int x : ga.del) next[static_cast<size_t>(x) / 64] &= ~(uint64_t{1} << (x % 64));
    for (int x : ga.add) next[static_cast<size_t>(x) / 64] |= uint64_t{1} << (x % 64);
    return !index_.count(next);
  }
  void found(int si, TaskPlan& out) const {
    for (int at = si; parent_[static_cast<size_t>(at)].first >= 0; at = parent_[static_cast<size_t>(at)].first) {
      const auto& ga = actions_[static_cast<size_t>(parent_[static_cast<size_t>(at)].second)];
      out.steps.push_back({ga.action->name, ga.args});
    }
    std::reverse(out.steps.begin(), out.steps.end());
    out.status = TaskPlan::Status::kFound;
    out.states = states_.size();
  }
  void give_up(TaskPlan& out) const {
    out.status = TaskPlan::Status::kLimit;
    out.states = states_.size();
    out.reason = "gave up after " + std::to_string(states_.size()) + " states (raise the limit or give fewer objects)";
  }
  const std::vector<GroundAction>& actions_;
  const Ground& goal_;
  std::vector<State> states_;
  std::vector<std::pair<int, int>> parent_;
  std::unordered_map<State, int, StateHash> index_;
};

}  // namespace

TaskPlan plan_task(const pddl::Domain& d, const pddl::Problem& p, const TaskPlannerOptions& options) {
  TaskPlan out;
  Grounder grounder(d, p);
  const std::vector<GroundAction> actions = ground_all(d, p, grounder);
  out.ground_actions = actions.size();
  const Ground goal = grounder.ground(p.goal, {});
  BreadthFirst search(actions, goal, initial_state(p, grounder));
  search.run(options, out);
  return out;
}

}  // namespace gnnav::runtime
