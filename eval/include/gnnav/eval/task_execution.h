#pragma once
// Instruction following in the simulator: an instruction becomes a goal (the goal
// parser), the goal a plan (the household planner, from what the robot knows of the floorplan),
// and the plan is carried out step by step on a simulated copy of the floorplan's state: the
// household domain's facts, on which each step's precondition is checked and its effects applied
// as household.pddl states them, with the geometry the PDDL leaves out.
//   search(o)   a GNN-Nav search for o's class (the runtime's SearchSession, ideal detection,
//               `search_steps` actions); found, the object is seen and the robot replans from
//               there. With `open_containers`, a failed search then opens the closed containers
//               the model ranks likeliest for the class (at most `containers_to_open`), looking
//               inside each.
//   goto(o)     A* to a viewpoint of o within 1.0 m (within the robot's reach, 1.25 m, if none), facing it
//   pick, pick-from, put, put-inside, open, close, toggle-on, cook, rinse, slice, give
//               the domain's preconditions on the simulated facts (the hand empty or holding,
//               the container open, ...), and the robot within reach of what it is at
// Navigation succeeds when every search and goto reached its object; execution when the goal
// holds in the simulated state at the end.
#include <string>
#include <vector>

#include "gnnav/eval/search_agents.h"
#include "gnnav/runtime/goal_parser.h"
#include "gnnav/runtime/household.h"
#include "gnnav/runtime/runtime_model.h"
#include "gnnav/sim/search_world.h"

namespace gnnav::eval {

struct TaskExecutionOptions {
  int search_steps = 100;  // actions per search, as in the search benchmark
  bool open_containers = false;
  int containers_to_open = 5;
};

struct TaskOutcome {
  std::string goal;     // as parsed
  bool parsed = false;  // the parser's goal is the intended one
  bool nav_success = false, exe_success = false;
  int steps = 0;                   // primitive navigation actions
  int searches = 0;                // search steps carried out (objects the robot did not see)
  std::vector<std::string> trace;  // every executed plan step, and what happened
  std::string failure;             // why, when a step failed
};

TaskOutcome execute_instruction(const sim::SearchWorld& world, const runtime::RuntimeModel& model,
                                const sim::CategoryOf& categories, runtime::GoalParser& parser,
                                const std::string& instruction, const runtime::TaskGoal& intended,
                                const runtime::Pose& start, uint64_t seed, const TaskExecutionOptions& options = {});

}  // namespace gnnav::eval
