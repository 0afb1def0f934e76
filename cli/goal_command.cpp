// `gnnav goal`: instructions to goals (action, object, subject).
//   gnnav goal "Cut the bread with the knife."      one JSON object
//   gnnav goal --file FILE                          JSON lines, one per instruction line
// (`gnnav goal train` is in goal_train_command.cpp: it needs the trainer, which this program,
// gnnav-sim, never loads.)
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "command_table.h"
#include "commands.h"
#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/common/text_lines.h"
#include "gnnav/eval/task_execution.h"
#include "gnnav/eval/thor_tasks.h"
#include "gnnav/runtime/goal_parser.h"
#include "gnnav/runtime/household.h"
#include "gnnav/runtime/label_mapper.h"
#include "gnnav/runtime/task_planner.h"
#include "gnnav/sim/floorplans.h"

namespace gnnav::cli {
namespace {

namespace fs = std::filesystem;

std::string default_goal_model() {
  return build_model(
      "goal-parser.safetensors",
      "scripts/build.sh trains it when ../shared/data is there; or train one with `gnnav goal train` and give --model");
}

std::string goal_json(const runtime::Goal& g, const std::string& instruction) {
  JsonWriter j(0);
  j.begin_object()
      .field("instruction", instruction)
      .field("task", g.task)
      .field("action", g.action)
      .field("object", g.object)
      .field("subject", g.subject);
  j.field("goal", g.sgl()).key("confidence").begin_object();
  j.field("action", g.confidence[0]).field("object", g.confidence[1]).field("subject", g.confidence[2]).end_object();
  // The words the slots came from (token indices, -1: none), for showing what was understood.
  j.key("words")
      .begin_object()
      .field("object", static_cast<int64_t>(g.object_word))
      .field("subject", static_cast<int64_t>(g.subject_word))
      .end_object();
  j.end_object();
  return j.str();
}

// Why a line of `goal --file` is no instruction ("" when it is one): empty, or not text (a
// control character, or bytes that are not UTF-8).
std::string line_problem(std::string_view line) {
  if (line.find_first_not_of(" \t") == std::string_view::npos) return "expected an instruction, found an empty line";
  for (size_t i = 0; i < line.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(line[i]);
    if (c < 0x20 && c != '\t')
      return "expected text, found the control byte " + std::to_string(c) + " at column " + std::to_string(i + 1);
    if (c < 0x80) continue;
    const int extra = c >= 0xF0 && c < 0xF5 ? 3 : c >= 0xE0 ? 2 : c >= 0xC2 && c < 0xE0 ? 1 : -1;
    bool ok = extra > 0;
    for (int k = 1; ok && k <= extra; ++k)
      ok = i + static_cast<size_t>(k) < line.size() &&
           (static_cast<unsigned char>(line[i + static_cast<size_t>(k)]) & 0xC0) == 0x80;
    if (!ok) return "expected UTF-8 text, found the byte " + std::to_string(c) + " at column " + std::to_string(i + 1);
    i += static_cast<size_t>(extra);
  }
  return "";
}

struct GoalArgs {
  std::string instruction, file, model, vectors;
};

void run_goal(const GoalArgs& a) {
  if (a.instruction.empty() == a.file.empty()) throw Error("gnnav goal: give one instruction, or --file FILE");
  const std::string model = a.model.empty() ? default_goal_model() : a.model;
  if (!fs::exists(model))
    throw Error(model + ": no goal parser there (train one with `gnnav goal train`, or give --model)");
  std::optional<models::WordVectors> vectors;
  if (!a.vectors.empty()) vectors = models::WordVectors::load(a.vectors);
  runtime::GoalParser parser = runtime::GoalParser::load(model, vectors ? &*vectors : nullptr);
  if (const auto t = parser.model().metadata.find("gnnav_goal_tasks");
      t != parser.model().metadata.end() && t->second == "cut")
    std::fprintf(stderr, "gnnav goal: note: %s knows the cut task only (it was trained without the SGL templates)\n",
                 model.c_str());
  if (!a.instruction.empty()) {
    std::printf("%s\n", goal_json(parser.parse(a.instruction), a.instruction).c_str());
    return;
  }
  const std::string text = read_whole_file(a.file);
  for_each_line(text, [&](std::string_view line, size_t no) {
    const std::string problem = line_problem(line);
    if (!problem.empty()) {
      JsonWriter j(0);
      j.begin_object()
          .field("file", a.file)
          .field("line", static_cast<int64_t>(no))
          .field("error", problem)
          .end_object();
      std::printf("%s\n", j.str().c_str());
      return;
    }
    std::printf("%s\n", goal_json(parser.parse(line), std::string(line)).c_str());
  });
}

struct PlanArgs {
  std::string instruction, scene, model, link_model;
  bool json = false, items_seen = false, simulate = false, open_containers = false;
  uint64_t seed = 0;
};

// gnnav plan --simulate: the plan carried out in the simulator (searches with the link model).
void run_simulated_plan(const PlanArgs& a, runtime::GoalParser& parser) {
  const runtime::RuntimeModel model = runtime::RuntimeModel::load(
      a.link_model.empty() ? build_model("link-thor101.safetensors", "scripts/build.sh trains it; or give --link-model")
                           : a.link_model);
  const fs::path scene_path(a.scene);
  const fs::path reachable = sim::reachable_for_scene(scene_path);
  const sim::SearchWorld world(sim::load_thor_scene(a.scene), runtime::load_thor_reachable(reachable));
  runtime::LabelMapperOptions lo;
  lo.ai2thor_aliases = true;
  const runtime::LabelMapper mapper(model, nullptr, lo);
  sim::CategoryOf categories;
  for (const auto& o : world.scene().objects)
    if (!categories.count(o.type)) categories[o.type] = mapper.map(o.type).category;
  const auto goal = parser.parse(a.instruction);
  const auto episode = sim::draw_episode(world, 0, world.scene().objects.front().type, a.seed, false);
  eval::TaskExecutionOptions eo;
  eo.open_containers = a.open_containers;
  const auto r = eval::execute_instruction(world, model, categories, parser, a.instruction,
                                           {goal.action, goal.object, goal.subject}, episode->start, episode->seed, eo);
  if (a.json) {
    JsonWriter j(0);
    j.begin_object().field("instruction", a.instruction).field("scene", world.scene().name).field("goal", r.goal);
    j.key("trace").begin_array();
    for (const auto& t : r.trace) j.value(t);
    j.end_array().field("nav_success", r.nav_success).field("exe_success", r.exe_success).field("steps", r.steps);
    if (!r.failure.empty()) j.field("failure", r.failure);
    j.end_object();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf("goal: %s\n", r.goal.c_str());
    for (const auto& t : r.trace) std::printf("  %s\n", t.c_str());
    std::printf("navigation %s, execution %s, %d navigation actions\n", r.nav_success ? "succeeded" : "failed",
                r.exe_success ? "succeeded" : "failed", r.steps);
  }
}

// gnnav plan: instruction -> goal -> household problem from the scene -> optimal plan.
void run_plan(const PlanArgs& a) {
  const std::string model = a.model.empty() ? default_goal_model() : a.model;
  if (!fs::exists(model))
    throw Error(model + ": no goal parser there (train one with `gnnav goal train`, or give --model)");
  runtime::GoalParser parser = runtime::GoalParser::load(model);
  if (a.simulate) return run_simulated_plan(a, parser);
  const runtime::Goal goal = parser.parse(a.instruction);
  const sim::ThorScene scene = sim::load_thor_scene(a.scene);
  std::string why;
  const auto problem = runtime::household_problem(eval::thor_task_objects(scene, a.items_seen),
                                                  {goal.action, goal.object, goal.subject}, &why);
  runtime::TaskPlan plan;
  if (problem)
    plan = runtime::plan_task(runtime::household_domain(), *problem);
  else
    plan.reason = why;
  if (a.json) {
    JsonWriter j(0);
    j.begin_object().field("instruction", a.instruction).field("scene", scene.name).field("goal", goal.sgl());
    j.field("found", plan.found()).key("plan").begin_array();
    for (const auto& s : plan.steps) j.value(s.str());
    j.end_array().field("search_steps",
                        static_cast<int64_t>(std::count_if(plan.steps.begin(), plan.steps.end(),
                                                           [](const auto& s) { return s.action == "search"; })));
    if (!plan.found()) j.field("reason", plan.reason);
    j.field("states", static_cast<int64_t>(plan.states)).end_object();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf("goal: %s (confidence %.2f / %.2f / %.2f)\n", goal.sgl().c_str(), goal.confidence[0],
                goal.confidence[1], goal.confidence[2]);
    if (!plan.found()) {
      std::printf("no plan: %s\n", plan.reason.c_str());
    } else {
      for (size_t i = 0; i < plan.steps.size(); ++i) std::printf("  %zu. %s\n", i + 1, plan.steps[i].str().c_str());
    }
  }
  if (!plan.found()) throw Error("gnnav plan: " + plan.reason);
}

}  // namespace

void add_plan_command(CLI::App& app) {
  auto a = std::make_shared<PlanArgs>();
  auto* cmd = app.add_subcommand("plan", std::string(summary_of("plan")));
  cmd->add_option("instruction", a->instruction, "The instruction, e.g. \"Cut the bread with the knife.\"")->required();
  cmd->add_option("--scene", a->scene, "thor/scenes/FloorPlanN.json")->required()->check(CLI::ExistingFile);
  cmd->add_option("--model", a->model, "The goal parser (default: the build's goal-parser.safetensors)");
  cmd->add_flag("--items-seen", a->items_seen, "The robot already knows where every item is (no search steps)");
  cmd->add_flag("--json", a->json, "Print one JSON object");
  cmd->add_flag("--simulate", a->simulate,
                "Carry the plan out in the simulator (its reachable grid beside the scene) and print the trace");
  cmd->add_option(
         "--link-model", a->link_model,
         "With --simulate: the link-prediction model the searches use (default: the build's link-thor101.safetensors)")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--open-containers", a->open_containers, "With --simulate: open likely containers when a search fails");
  cmd->add_option("--seed", a->seed, "With --simulate: seed of the start pose")->capture_default_str();
  cmd->callback([a] { run_plan(*a); });
}

void add_goal_command(CLI::App& app) {
  auto a = std::make_shared<GoalArgs>();
  auto* cmd = app.add_subcommand("goal", std::string(summary_of("goal")));
  cmd->footer("gnnav goal train --help: train the parser (the trainer's program, gnnav-learn).");
  cmd->add_option("instruction", a->instruction, "The instruction, e.g. \"Cut the bread with the knife.\"");
  cmd->add_option("--file", a->file, "One instruction per line; prints JSON lines")->check(CLI::ExistingFile);
  cmd->add_option("--model", a->model, "The goal parser (default: the build's goal-parser.safetensors)");
  cmd->add_option("--vectors", a->vectors, "Word vectors for words the parser has not seen")->check(CLI::ExistingFile);
  cmd->callback([a] { run_goal(*a); });
}

}  // namespace gnnav::cli
