// `gnnav goal`: instructions to goals (action, object, subject).
//   gnnav goal "Cut the bread with the knife."      one JSON object
//   gnnav goal --file FILE                          JSON lines, one per instruction line
//   gnnav goal train --templates sgl_templates.json --embeddings glove.gnnv --out goal.safetensors
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <optional>
#include <string>

#include "commands.h"
#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/common/text_lines.h"
#include "gnnav/runtime/goal_parser.h"
#include "gnnav/eval/task_execution.h"
#include "gnnav/eval/thor_tasks.h"
#include "gnnav/runtime/label_mapper.h"
#include "gnnav/runtime/household.h"
#include "gnnav/runtime/task_planner.h"
#include "gnnav/train/goal_trainer.h"

namespace gnnav::cli {
namespace {

namespace fs = std::filesystem;

std::string default_goal_model() {
  return build_model("goal-parser.safetensors", "scripts/build.sh trains it when ../shared/data is there; or train one with `gnnav goal train` and give --model");
}

std::string goal_json(const runtime::Goal& g, const std::string& instruction) {
  JsonWriter j(0);
  j.begin_object().field("instruction", instruction).field("action", g.action).field("object", g.object).field("subject", g.subject);
  j.field("goal", g.sgl()).key("confidence").begin_object();
  j.field("action", g.confidence[0]).field("object", g.confidence[1]).field("subject", g.confidence[2]).end_object().end_object();
  return j.str();
}

struct GoalArgs {
  std::string instruction, file, model, vectors;
};

void run_goal(const GoalArgs& a) {
  if (a.instruction.empty() == a.file.empty()) throw Error("gnnav goal: give one instruction, or --file FILE");
  const std::string model = a.model.empty() ? default_goal_model() : a.model;
  if (!fs::exists(model)) throw Error(model + ": no goal parser there (train one with `gnnav goal train`, or give --model)");
  std::optional<models::WordVectors> vectors;
  if (!a.vectors.empty()) vectors = models::WordVectors::load(a.vectors);
  runtime::GoalParser parser = runtime::GoalParser::load(model, vectors ? &*vectors : nullptr);
  if (!a.instruction.empty()) {
    std::printf("%s\n", goal_json(parser.parse(a.instruction), a.instruction).c_str());
    return;
  }
  const std::string text = read_whole_file(a.file);
  for_each_line(text, [&](std::string_view line, size_t) {
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    if (line.empty()) return;
    std::printf("%s\n", goal_json(parser.parse(line), std::string(line)).c_str());
  });
}

struct TrainArgs {
  std::string templates, cut_templates, embeddings, out, report, robustness;
  train::GoalDataOptions data;
  train::GoalTrainOptions train;
  bool quiet = false;
};

void run_goal_train(TrainArgs a) {
  const models::WordVectors vectors = models::WordVectors::load(a.embeddings);
  const auto data = train::make_goal_dataset(a.templates, a.cut_templates, a.data);
  a.train.progress = !a.quiet;
  auto r = train::train_goal_parser(data, vectors, a.train);
  // Wording no template has (synonyms, word order, politeness, implicit requests): measured, never trained on.
  struct Probe {
    std::string text, expected, got;
  };
  std::vector<Probe> probes;
  if (!a.robustness.empty()) {
    const std::string blob = models::serialize_goal_model(r.model);
    runtime::GoalParser parser = runtime::GoalParser::from_bytes(blob, "the new model", &vectors);
    for_each_line(read_whole_file(a.robustness), [&](std::string_view line, size_t no) {
      if (line.empty() || line.front() == '#') return;
      const size_t t1 = line.find('\t'), t2 = line.find('\t', t1 + 1), t3 = line.find('\t', t2 + 1);
      if (t1 == std::string_view::npos || t2 == std::string_view::npos || t3 == std::string_view::npos)
        throw Error(a.robustness + ": line " + std::to_string(no) + ": expected instruction<TAB>action<TAB>object<TAB>subject");
      Probe p{std::string(line.substr(0, t1)), std::string(line.substr(t1 + 1, t2 - t1 - 1)) + " " + std::string(line.substr(t2 + 1, t3 - t2 - 1)) + " " +
                                                   std::string(line.substr(t3 + 1)), ""};
      p.got = parser.parse(p.text).sgl();
      probes.push_back(std::move(p));
    });
  }
  r.model.metadata["gnnav_goal_test_accuracy"] = std::to_string(r.test.goal);
  write_file_atomically(a.out, models::serialize_goal_model(r.model));
  int right = 0;
  for (const auto& p : probes) right += p.got == p.expected;
  if (!a.report.empty()) {
    JsonWriter j;
    j.begin_object().field("templates", data.templates).field("held_out_templates", data.held_out_templates);
    j.field("train_sentences", static_cast<int64_t>(data.train.size())).field("test_sentences", static_cast<int64_t>(data.test.size()));
    for (const auto& [name, acc] : {std::pair{"train", &r.train}, std::pair{"test_held_out_templates", &r.test}}) {
      j.key(name).begin_object();
      for (size_t k = 0; k < models::kGoalSlots; ++k) j.field(models::goal_slot_names()[k], acc->slot[k]);
      j.field("goal", acc->goal).end_object();
    }
    j.key("robustness").begin_object().field("right", right).field("total", static_cast<int64_t>(probes.size())).key("cases").begin_array();
    for (const auto& p : probes) j.begin_object().field("instruction", p.text).field("expected", p.expected).field("got", p.got).end_object();
    j.end_array().end_object().field("final_loss", r.final_loss).field("seconds", r.seconds).end_object();
    write_file_atomically(a.report, j.str() + "\n");
  }
  if (!a.quiet) {
    std::printf("goal parser: %d templates (%d held out), %zu training and %zu test sentences, %.1f s\n", data.templates,
                data.held_out_templates, data.train.size(), data.test.size(), r.seconds);
    std::printf("held-out templates: action %.2f%%  object %.2f%%  subject %.2f%%  whole goal %.2f%%\n", 100 * r.test.slot[0],
                100 * r.test.slot[1], 100 * r.test.slot[2], 100 * r.test.goal);
    if (!probes.empty()) {
      std::printf("wording no template has: %d of %zu right\n", right, probes.size());
      for (const auto& p : probes)
        if (p.got != p.expected) std::printf("  %-50s expected %-28s got %s\n", p.text.c_str(), p.expected.c_str(), p.got.c_str());
    }
    std::printf("wrote %s\n", a.out.c_str());
  }
}

struct PlanArgs {
  std::string instruction, scene, model, link_model;
  bool json = false, items_seen = false, simulate = false, open_containers = false;
  uint64_t seed = 0;
};

// gnnav plan --simulate: the plan carried out in the simulator (searches with the link model).
void run_simulated_plan(const PlanArgs& a, runtime::GoalParser& parser) {
  const runtime::RuntimeModel model = runtime::RuntimeModel::load(
      a.link_model.empty() ? build_model("link-thor101.safetensors", "scripts/build.sh trains it; or give --link-model") : a.link_model);
  const fs::path scene_path(a.scene);
  const fs::path reachable = scene_path.parent_path().parent_path() / "reachable" / scene_path.filename();
  const eval::SearchWorld world(eval::load_thor_scene(a.scene), runtime::load_thor_reachable(reachable));
  runtime::LabelMapperOptions lo;
  lo.ai2thor_aliases = true;
  const runtime::LabelMapper mapper(model, nullptr, lo);
  eval::CategoryOf categories;
  for (const auto& o : world.scene().objects)
    if (!categories.count(o.type)) categories[o.type] = mapper.map(o.type).category;
  const auto goal = parser.parse(a.instruction);
  const auto episode = eval::draw_episode(world, 0, world.scene().objects.front().type, a.seed, false);
  eval::TaskExecutionOptions eo;
  eo.open_containers = a.open_containers;
  const auto r = eval::execute_instruction(world, model, categories, parser, a.instruction, {goal.action, goal.object, goal.subject},
                                           episode->start, episode->seed, eo);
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
  if (!fs::exists(model)) throw Error(model + ": no goal parser there (train one with `gnnav goal train`, or give --model)");
  runtime::GoalParser parser = runtime::GoalParser::load(model);
  if (a.simulate) return run_simulated_plan(a, parser);
  const runtime::Goal goal = parser.parse(a.instruction);
  const eval::ThorScene scene = eval::load_thor_scene(a.scene);
  std::string why;
  const auto problem = runtime::household_problem(eval::thor_task_objects(scene, a.items_seen), {goal.action, goal.object, goal.subject}, &why);
  runtime::TaskPlan plan;
  if (problem) plan = runtime::plan_task(runtime::household_domain(), *problem);
  else plan.reason = why;
  if (a.json) {
    JsonWriter j(0);
    j.begin_object().field("instruction", a.instruction).field("scene", scene.name).field("goal", goal.sgl());
    j.field("found", plan.found()).key("plan").begin_array();
    for (const auto& s : plan.steps) j.value(s.str());
    j.end_array().field("search_steps", static_cast<int64_t>(std::count_if(plan.steps.begin(), plan.steps.end(), [](const auto& s) { return s.action == "search"; })));
    if (!plan.found()) j.field("reason", plan.reason);
    j.field("states", static_cast<int64_t>(plan.states)).end_object();
    std::printf("%s\n", j.str().c_str());
  } else {
    std::printf("goal: %s (confidence %.2f / %.2f / %.2f)\n", goal.sgl().c_str(), goal.confidence[0], goal.confidence[1], goal.confidence[2]);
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
  auto* cmd = app.add_subcommand("plan", "An instruction to a goal and an optimal plan in an AI2-THOR floorplan, with search steps for unseen objects");
  cmd->add_option("instruction", a->instruction, "The instruction, e.g. \"Cut the bread with the knife.\"")->required();
  cmd->add_option("--scene", a->scene, "thor/scenes/FloorPlanN.json")->required()->check(CLI::ExistingFile);
  cmd->add_option("--model", a->model, "The goal parser (default: the build's goal-parser.safetensors)");
  cmd->add_flag("--items-seen", a->items_seen, "The robot already knows where every item is (no search steps)");
  cmd->add_flag("--json", a->json, "Print one JSON object");
  cmd->add_flag("--simulate", a->simulate, "Carry the plan out in the simulator (its reachable grid beside the scene) and print the trace");
  cmd->add_option("--link-model", a->link_model, "With --simulate: the link-prediction model the searches use (default: the build's link-thor101.safetensors)")->check(CLI::ExistingFile);
  cmd->add_flag("--open-containers", a->open_containers, "With --simulate: open likely containers when a search fails");
  cmd->add_option("--seed", a->seed, "With --simulate: seed of the start pose")->capture_default_str();
  cmd->callback([a] { run_plan(*a); });
}

void add_goal_command(CLI::App& app) {
  auto a = std::make_shared<GoalArgs>();
  auto* cmd = app.add_subcommand("goal", "Instructions to goals (action, object, subject), e.g. \"cut bread knife\"");
  cmd->add_option("instruction", a->instruction, "The instruction, e.g. \"Cut the bread with the knife.\"");
  cmd->add_option("--file", a->file, "One instruction per line; prints JSON lines")->check(CLI::ExistingFile);
  cmd->add_option("--model", a->model, "The goal parser (default: the build's goal-parser.safetensors)");
  cmd->add_option("--vectors", a->vectors, "Word vectors for words the parser has not seen")->check(CLI::ExistingFile);
  cmd->callback([cmd, a] {
    if (cmd->get_subcommands().empty()) run_goal(*a);
  });
  auto t = std::make_shared<TrainArgs>();
  auto* tr = cmd->add_subcommand("train", "Train the goal parser on the SGL templates (and the built-in cut templates)");
  tr->add_option("--templates", t->templates, "sgl_templates.json (without it: the built-in cut templates alone, as the embedded default uses)")->check(CLI::ExistingFile);
  tr->add_option("--cut-templates", t->cut_templates, "Cut templates in the same layout (default: the built-in ones)")->check(CLI::ExistingFile);
  tr->add_option("--embeddings", t->embeddings, "The GloVe cache (gnnav embeddings import)")->required()->check(CLI::ExistingFile);
  tr->add_option("--out", t->out, "The model file to write")->required();
  tr->add_option("--report", t->report, "Write accuracies (held-out templates, robustness) as JSON here");
  tr->add_option("--robustness", t->robustness, "TSV of instruction, action, object, subject: wording no template has")->check(CLI::ExistingFile);
  tr->add_option("--steps", t->train.steps, "Optimiser steps")->capture_default_str();
  tr->add_option("--seed", t->train.seed, "Seed")->capture_default_str();
  tr->add_flag("-q,--quiet", t->quiet, "No progress or summary");
  tr->callback([t] { run_goal_train(*t); });
}

}  // namespace gnnav::cli
