#pragma once
// Carrying out pddl.h actions on a set of ground facts (closed world: an atom not in the set is
// false). An action bound to objects says what must hold before it and what it makes true and
// false; a simulator that executes plans keeps its world this way, so what each action needs and
// does is read from the domain, not restated beside it.
#include <map>
#include <set>
#include <string>
#include <vector>

#include "gnnav/runtime/pddl.h"

namespace gnnav::runtime::pddl {

using Binding = std::map<std::string, std::string>;  // ?variable -> object

Atom bind(const Atom& atom, const Binding& binding);  // objects stay, variables take their object
Formula bind(const Formula& formula, const Binding& binding);

// An action with its parameters bound to objects: every formula and literal in it is ground.
struct GroundAction {
  std::string name;
  std::vector<std::string> args;
  Formula precondition;
  std::vector<Atom> add, del;
};

// The domain's action `name` bound to `args`, one per parameter; throws gnnav::Error for an
// action the domain lacks or a wrong number of arguments.
GroundAction ground_action(const Domain& domain, const std::string& name, const std::vector<std::string>& args);

class Facts {
 public:
  bool holds(const Atom& ground) const { return atoms_.count(ground) > 0; }
  bool holds(const Formula& ground) const;
  void set(const Atom& ground, bool on = true);
  // The deletes, then the adds, as the planner applies them: an atom both deleted and added stays.
  void apply(const GroundAction& action);
  // The arguments after `prefix` of the first fact (in sorted order) of `predicate` whose
  // arguments start with `prefix` and go on: find("inside", {"egg"}) says what the egg is inside,
  // find("robot-at") where the robot is. Empty when there is none.
  std::vector<std::string> find(const std::string& predicate, const std::vector<std::string>& prefix = {}) const;

 private:
  std::set<Atom> atoms_;
};

}  // namespace gnnav::runtime::pddl
