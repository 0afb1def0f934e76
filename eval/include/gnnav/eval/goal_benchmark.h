#pragma once
// `gnnav eval goals`: the goal parser against sentences whose goals are known, such as the
// hand-written natural requests of train/data/goal_natural_eval.tsv (never trained on). Reports,
// per task and overall, the exact-goal accuracy (all three slots right) and each slot's, and
// lists every miss.
//
// The tasks are read from the expected goal: clean, cook and cut by their action; `contain X
// hand` is delivery, any other `contain` pick-and-place (Symbolic Goal Learning's five tasks).
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "gnnav/runtime/goal_parser.h"

namespace gnnav::eval {

struct GoalCase {
  std::string text, action, object, subject;
  size_t line = 0;  // in its file, for the report
  std::string goal() const { return action + " " + object + " " + subject; }
};

// One of clean, cook, cut, pick_and_place, delivery.
std::string goal_task(const std::string& action, const std::string& subject);
// The five tasks, in report order.
const std::vector<std::string>& goal_tasks();

// A TSV of sentence<TAB>action<TAB>object<TAB>subject; blank lines and lines starting with '#'
// are skipped. Throws gnnav::Error naming the file and line of a malformed row (not four fields,
// an empty field, an action outside clean/cook/cut/contain).
std::vector<GoalCase> parse_goal_cases(std::string_view text, const std::string& name);
std::vector<GoalCase> read_goal_cases(const std::filesystem::path& path);

struct GoalScore {
  int cases = 0, exact = 0, action = 0, object = 0, subject = 0;
  double rate(int right) const { return cases > 0 ? static_cast<double>(right) / cases : 0.0; }
};

struct GoalMiss {
  GoalCase expected;
  runtime::Goal got;
};

struct GoalBenchmarkReport {
  std::string set;                         // the file's name
  std::map<std::string, GoalScore> tasks;  // by goal_task()
  GoalScore overall;
  std::vector<GoalMiss> misses;  // in file order
  double seconds = 0;
};

GoalBenchmarkReport run_goal_benchmark(runtime::GoalParser& parser, const std::vector<GoalCase>& cases,
                                       const std::string& set);
std::string goal_benchmark_json(const GoalBenchmarkReport& r);
std::string goal_benchmark_markdown(const GoalBenchmarkReport& r);

}  // namespace gnnav::eval
