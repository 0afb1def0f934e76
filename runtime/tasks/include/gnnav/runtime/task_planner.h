#pragma once
// An optimal planner for pddl.h problems: breadth-first search over ground states, so the
// first plan found has the fewest actions. Grounding binds every action's parameters to the
// objects of matching types and drops the bindings whose static preconditions (predicates no
// action changes) fail in the initial state, which keeps household problems to a few hundred
// ground actions. Says clearly when there is no plan, or when the state limit was reached.
#include <cstddef>
#include <string>
#include <vector>

#include "gnnav/runtime/pddl.h"

namespace gnnav::runtime {

struct PlanStep {
  std::string action;
  std::vector<std::string> args;
  std::string str() const;  // "(pick apple countertop)"
};

struct TaskPlannerOptions {
  size_t max_states = 2'000'000;  // states stored before giving up (kLimit)
};

struct TaskPlan {
  enum class Status { kFound, kUnsolvable, kLimit };
  Status status = Status::kUnsolvable;
  std::vector<PlanStep> steps;
  size_t states = 0, ground_actions = 0;
  std::string reason;  // why not found, as a sentence
  bool found() const { return status == Status::kFound; }
};

TaskPlan plan_task(const pddl::Domain& domain, const pddl::Problem& problem, const TaskPlannerOptions& options = {});

}  // namespace gnnav::runtime
