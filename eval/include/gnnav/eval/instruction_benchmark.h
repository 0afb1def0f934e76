#pragma once
// `gnnav eval instructions`: the paper's four household tasks in the 30 AI2-THOR kitchens, as
// Table II reports them: per task, the navigation success rate (every search and goto reached
// its object) and the execution success rate (the goal holds at the end), with and without
// opening likely containers when a search fails.
// The tasks are pick and place (apple, bread, fork, lettuce, potato or tomato onto a plate, a
// bowl or the sink), cook (bread, egg, lettuce, potato or tomato with the microwave, the toaster
// or a stove burner), clean (mug, spatula, cup, butter knife, pan, bowl, plate or pot in the
// sink) and cut (bread, lettuce, potato or tomato with a knife).
// Per kitchen and task, up to `per_kitchen` (target, subject) pairs present in the kitchen are
// drawn from a seed; each becomes an instruction ("Put the apple in the bowl.") that goes
// through the goal parser, the planner and the simulator from a random start.
#include <map>
#include <string>
#include <vector>

#include "gnnav/common/json_writer.h"
#include "gnnav/runtime/goal_parser.h"
#include "gnnav/runtime/runtime_model.h"
#include "gnnav/runtime/search_session.h"

namespace gnnav::eval {

struct InstructionBenchmarkOptions {
  int per_kitchen = 2;
  uint64_t seed = 0;
  int search_steps = runtime::SearchOptions{}.max_steps;  // actions per search: the runtime's budget
  bool progress = true;
};

struct TaskRates {
  int episodes = 0;
  double nav_success_rate = 0, exe_success_rate = 0, parse_rate = 0;
  double search_rate = 0;             // episodes with at least one search step (an object the robot did not see)
  void to_json(JsonWriter& j) const;  // the report's without_opening.TASK / with_opening.TASK object
};

struct InstructionBenchmarkReport {
  InstructionBenchmarkOptions options;
  std::map<std::string, TaskRates> without_opening, with_opening;  // per task
  struct Row {
    std::string scene, task, instruction, goal, failure_without, failure_with;
    bool nav_without, exe_without, nav_with, exe_with;
    int searches;                       // search steps, without opening containers
    void to_json(JsonWriter& j) const;  // one object of the report's episodes
  };
  std::vector<Row> rows;
  double seconds = 0;
};

InstructionBenchmarkReport run_instruction_benchmark(const runtime::RuntimeModel& model, runtime::GoalParser& parser,
                                                     const std::string& data,
                                                     const InstructionBenchmarkOptions& options = {});
// The JSON report: written from the structs above (their to_json()); nothing in C++ reads it back
// (the Python tests do), so there is no from_json.
std::string instruction_benchmark_json(const InstructionBenchmarkReport& report);
std::string instruction_benchmark_markdown(const InstructionBenchmarkReport& report);

}  // namespace gnnav::eval
