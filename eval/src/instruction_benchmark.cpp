#include "gnnav/eval/instruction_benchmark.h"

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <set>

#include "gnnav/common/hash.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/common/progress.h"
#include "gnnav/common/random.h"
#include "gnnav/eval/task_execution.h"
#include "gnnav/eval/thor_tasks.h"
#include "gnnav/runtime/label_mapper.h"

namespace gnnav::eval {
namespace fs = std::filesystem;

namespace {

struct TaskSpec {
  std::string task, action;
  std::vector<std::string> targets, subjects;  // classes (lower-case, as the goal parser answers)
};

const std::vector<TaskSpec>& task_specs() {
  static const std::vector<TaskSpec> t = {
      {"pick_and_place",
       "contain",
       {"apple", "bread", "fork", "lettuce", "potato", "tomato"},
       {"plate", "bowl", "sink"}},
      {"cook", "cook", {"bread", "egg", "lettuce", "potato", "tomato"}, {"microwave", "toaster", "stoveburner"}},
      {"clean", "clean", {"mug", "spatula", "cup", "butterknife", "pan", "bowl", "plate", "pot"}, {"sink"}},
      {"cut", "cut", {"bread", "lettuce", "potato", "tomato"}, {"knife"}}};
  return t;
}

// The words of a class, as an instruction says them.
std::string words(const std::string& cls) {
  if (cls == "butterknife") return "butter knife";
  if (cls == "stoveburner") return "stove burner";
  return cls;
}

std::string instruction_for(const std::string& task, const std::string& x, const std::string& y) {
  if (task == "pick_and_place") return "Put the " + words(x) + " in the " + words(y) + ".";
  if (task == "cook")
    return y == "stoveburner" ? "Cook the " + words(x) + " on the stove burner."
                              : "Cook the " + words(x) + " in the " + words(y) + ".";
  if (task == "clean") return "Wash the " + words(x) + ".";
  return "Cut the " + words(x) + " with the knife.";
}

// The (target, subject) pairs of a task present in the kitchen, up to `per_kitchen` of them drawn
// from the seed.
std::vector<std::pair<std::string, std::string>> kitchen_task_pairs(const TaskSpec& spec,
                                                                    const std::set<std::string>& present,
                                                                    const std::string& kitchen,
                                                                    const InstructionBenchmarkOptions& o) {
  std::vector<std::pair<std::string, std::string>> pairs;
  for (const auto& x : spec.targets)
    for (const auto& y : spec.subjects)
      if (present.count(x) && present.count(y == "knife" ? "knife" : y) && x != y) pairs.emplace_back(x, y);
  Rng rng(o.seed ^ fnv1a64(kitchen + "/" + spec.task));
  rng.shuffle(pairs);
  if (pairs.size() > static_cast<size_t>(o.per_kitchen)) pairs.resize(static_cast<size_t>(o.per_kitchen));
  return pairs;
}

// A start pose from the seed (any free cell and heading), and the episode's seed after it.
std::pair<runtime::Pose, uint64_t> instruction_start(const sim::SearchWorld& w, const std::string& kitchen,
                                                     const std::string& text, uint64_t seed) {
  std::vector<runtime::Cell> free_cells;
  for (int r = 0; r < w.grid().height(); ++r)
    for (int c = 0; c < w.grid().width(); ++c)
      if (w.grid().free({c, r})) free_cells.push_back({c, r});
  Rng sr(seed ^ fnv1a64(kitchen + "/" + text));
  const runtime::Pose start{free_cells[sr.below(free_cells.size())], static_cast<int>(sr.below(8))};
  return {start, sr.next()};
}

void count_outcome(TaskRates& t, const TaskOutcome& r) {
  ++t.episodes;
  t.nav_success_rate += r.nav_success;
  t.exe_success_rate += r.exe_success;
  t.parse_rate += r.parsed;
  t.search_rate += r.searches > 0;
}

// One instruction, without and with opening containers, from the same start: a row and the
// task's counts.
void run_instruction_episode(const sim::SearchWorld& w, const runtime::RuntimeModel& model,
                             const sim::CategoryOf& categories, runtime::GoalParser& parser, const std::string& kitchen,
                             const TaskSpec& spec, const std::string& x, const std::string& y,
                             InstructionBenchmarkReport& report) {
  const InstructionBenchmarkOptions& o = report.options;
  const runtime::TaskGoal intended{spec.action, x, spec.task == "cook" ? y : (spec.task == "clean" ? "sink" : y)};
  const std::string text = instruction_for(spec.task, x, y);
  const auto [start, seed] = instruction_start(w, kitchen, text, o.seed);
  TaskExecutionOptions eo;
  eo.search_steps = o.search_steps;
  const TaskOutcome a = execute_instruction(w, model, categories, parser, text, intended, start, seed, eo);
  eo.open_containers = true;
  const TaskOutcome b = execute_instruction(w, model, categories, parser, text, intended, start, seed, eo);
  report.rows.push_back({kitchen, spec.task, text, a.goal, a.failure, b.failure, a.nav_success, a.exe_success,
                         b.nav_success, b.exe_success, a.searches});
  count_outcome(report.without_opening[spec.task], a);
  count_outcome(report.with_opening[spec.task], b);
}

// Every task's drawn instructions in one kitchen.
void run_kitchen(const runtime::RuntimeModel& model, const runtime::LabelMapper& mapper, runtime::GoalParser& parser,
                 const fs::path& data, int k, InstructionBenchmarkReport& report) {
  const std::string name = "FloorPlan" + std::to_string(k);
  const sim::SearchWorld w(sim::load_thor_scene(data / "scenes" / (name + ".json")),
                           runtime::load_thor_reachable(data / "reachable" / (name + ".json")));
  sim::CategoryOf categories;
  for (const auto& obj : w.scene().objects)
    if (!categories.count(obj.type)) categories[obj.type] = mapper.map(obj.type).category;
  std::set<std::string> present;
  for (const auto& t : thor_task_objects(w.scene(), true)) present.insert(t.type);
  for (const auto& spec : task_specs())
    for (const auto& [x, y] : kitchen_task_pairs(spec, present, name, report.options))
      run_instruction_episode(w, model, categories, parser, name, spec, x, y, report);
}

}  // namespace

InstructionBenchmarkReport run_instruction_benchmark(const runtime::RuntimeModel& model, runtime::GoalParser& parser,
                                                     const std::string& data_dir,
                                                     const InstructionBenchmarkOptions& o) {
  const auto t0 = std::chrono::steady_clock::now();
  InstructionBenchmarkReport report;
  report.options = o;
  const fs::path data(data_dir);
  runtime::LabelMapperOptions lo;
  lo.ai2thor_aliases = true;
  const runtime::LabelMapper mapper(model, nullptr, lo);
  ProgressBar bar("kitchens", 30, ProgressBar::Unit::kItems, "kitchens");
  if (!o.progress) bar.set_enabled(false);
  for (int k = 1; k <= 30; ++k) {
    run_kitchen(model, mapper, parser, data, k, report);
    bar.update(static_cast<uint64_t>(k));
  }
  bar.finish();
  for (auto* m : {&report.without_opening, &report.with_opening})
    for (auto& [task, t] : *m)
      if (t.episodes > 0)
        t.nav_success_rate /= t.episodes, t.exe_success_rate /= t.episodes, t.parse_rate /= t.episodes,
            t.search_rate /= t.episodes;
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

void TaskRates::to_json(JsonWriter& j) const {
  j.begin_object()
      .field("nav_success_rate", nav_success_rate)
      .field("exe_success_rate", exe_success_rate)
      .field("parse_rate", parse_rate)
      .field("search_rate", search_rate)
      .field("episodes", episodes)
      .end_object();
}

void InstructionBenchmarkReport::Row::to_json(JsonWriter& j) const {
  j.begin_object()
      .field("scene", scene)
      .field("task", task)
      .field("instruction", instruction)
      .field("goal", goal)
      .field("nav", nav_without)
      .field("exe", exe_without)
      .field("nav_opening", nav_with)
      .field("exe_opening", exe_with)
      .field("failure", failure_without)
      .field("failure_opening", failure_with)
      .field("searches", searches)
      .end_object();
}

std::string instruction_benchmark_json(const InstructionBenchmarkReport& r) {
  JsonWriter j;
  j.begin_object();
  j.key("settings")
      .begin_object()
      .field("kitchens", 30)
      .field("per_kitchen", r.options.per_kitchen)
      .field("search_steps", r.options.search_steps);
  j.field("seed", r.options.seed).end_object();
  for (const auto& [key, m] :
       {std::pair{"without_opening", &r.without_opening}, std::pair{"with_opening", &r.with_opening}}) {
    j.key(key).begin_object();
    for (const auto& [task, t] : *m) t.to_json(j.key(task));
    j.end_object();
  }
  j.key("episodes").begin_array();
  for (const auto& row : r.rows) row.to_json(j);
  j.end_array().field("seconds", r.seconds).end_object();
  return j.str() + "\n";
}

std::string instruction_benchmark_markdown(const InstructionBenchmarkReport& r) {
  std::string out = "# Instruction following in the 30 AI2-THOR kitchens (%)\n\n";
  out += "| | cook | clean | cut | pick and place |\n| --- | --- | --- | --- | --- |\n";
  char line[256];
  for (const auto& [label, m, nav] :
       {std::tuple{"Nav", &r.without_opening, true}, std::tuple{"Exe", &r.without_opening, false},
        std::tuple{"Nav, opening containers", &r.with_opening, true},
        std::tuple{"Exe, opening containers", &r.with_opening, false}}) {
    out += std::string("| ") + label + " |";
    for (const char* task : {"cook", "clean", "cut", "pick_and_place"}) {
      const auto it = m->find(task);
      const double v = it == m->end() ? 0 : (nav ? it->second.nav_success_rate : it->second.exe_success_rate);
      std::snprintf(line, sizeof line, " %.1f |", 100 * v);
      out += line;
    }
    out += "\n";
  }
  out += "| with a search step |";
  for (const char* task : {"cook", "clean", "cut", "pick_and_place"}) {
    const auto it = r.without_opening.find(task);
    std::snprintf(line, sizeof line, " %.1f |", it == r.without_opening.end() ? 0 : 100 * it->second.search_rate);
    out += line;
  }
  out += "\n| episodes |";
  for (const char* task : {"cook", "clean", "cut", "pick_and_place"}) {
    const auto it = r.without_opening.find(task);
    std::snprintf(line, sizeof line, " %d |", it == r.without_opening.end() ? 0 : it->second.episodes);
    out += line;
  }
  out += "\n\nThe paper's Table II: Nav 47.5 / 62.5 / 55.0 / 47.5, Exe 42.5 / 62.5 / 20.0 / 45.0.\n";
  return out;
}

}  // namespace gnnav::eval
