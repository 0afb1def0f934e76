#pragma once
// The household domain (runtime/tasks/domains/household.pddl, embedded) and problems built
// from what the robot knows: the objects of the scene with their properties, where an item is
// (inside which openable container, if any), and whether the robot has seen it. A goal names
// classes (the goal parser's form: "cook egg microwave"); the problem takes one object of each
// class (a seen one first) and only the objects the goal needs (the goal's object and subject,
// the tools of its task, the containers they are inside), so plans stay small and optimal.
// An item class the scene does not show becomes an unseen object, which the plan searches for;
// a missing piece of furniture or appliance makes the goal impossible, and says so.
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "gnnav/runtime/pddl.h"

namespace gnnav::runtime {

// AI2-THOR's object types (5.0 names, "ButterKnife") by what the household tasks do with
// them: the one list, read by the problems below (an unseen item's traits) and by the goal
// parser's training sentences (train/goal_data.cpp) when no object_types.csv is given.
struct HouseholdTypes {
  std::vector<std::string> pickupable;  // the hand can carry it
  std::vector<std::string> receptacle;  // things go in or on it (furniture, appliances, dishes)
  std::vector<std::string> cleanable;   // the clean task's utensils and dishes
  std::vector<std::string> sliceable;   // the cut task's
  std::vector<std::string> cookable;    // what the cook task heats
};
const HouseholdTypes& household_types();

std::string_view household_domain_pddl();
const pddl::Domain& household_domain();  // parsed once

struct TaskObject {
  std::string name;   // unique PDDL name, e.g. "apple" or "cabinet_3"
  std::string type;   // lower-case class: "apple", "sinkbasin", "microwave", ...
  bool item = false;  // the hand can carry it (AI2-THOR's pickupable)
  bool receptacle = false, openable = false, open = false, toggleable = false, is_on = false;
  bool cooker = false, sink = false, faucet = false, knife = false, sliceable = false;
  bool seen = true;    // the robot knows where it is
  std::string inside;  // name of the openable container it is inside, or "" (used only when seen)
  std::string in;      // the receptacle the robot put it in or on, or ""
  bool held = false;   // in the robot's hand
};

// The domain's predicates that an object's fixed traits make true of it, in this order:
// receptacle, openable, open, toggleable, is-on, cooker, sink, faucet, knife, sliceable. The
// planner's problem and the simulator's true state both start from them.
std::vector<const char*> household_traits(const TaskObject& o);

struct TaskGoal {
  std::string action, object, subject;  // "cook", "egg", "microwave"; "hand" for delivery
};

// What a goal asks of the objects taken for its object (x) and subject (y): (delivered x) for
// "contain x hand", (in x y), (cooked x) for a cook with no subject ("unknown"), (cooked-in x y),
// (clean x) or (sliced x); nullopt for an action outside the five tasks.
std::optional<pddl::Atom> household_goal_atom(const TaskGoal& goal, const std::string& x, const std::string& y);

// The problem, or nullopt with the reason in `why` (an unknown object, a missing appliance, ...).
// `robot_at`: the object the robot stands at (it just found it), or "" for a start place of its own.
std::optional<pddl::Problem> household_problem(const std::vector<TaskObject>& scene, const TaskGoal& goal,
                                               std::string* why, const std::string& robot_at = "");

}  // namespace gnnav::runtime
