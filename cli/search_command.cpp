// gnnav search: one object search in a real AI2-THOR floorplan with ideal detections: one
// episode of the evaluation's simulator (eval/search_world.h) driven by the GNN-Nav agent (the
// runtime's SearchSession and the grid planner), like the paper's Fig. 4 runs.
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "command_table.h"
#include "commands.h"
#include "gnnav/common/error.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/eval/floorplans.h"
#include "gnnav/eval/search_agents.h"
#include "gnnav/eval/search_benchmark.h"
#include "gnnav/eval/search_world.h"
#include "gnnav/runtime/label_mapper.h"
#include "gnnav/runtime/labelled_model.h"
#include "gnnav/runtime/search_picture.h"
#include "gnnav/runtime/search_session.h"

namespace gnnav::cli {

namespace {

struct SearchArgs {
  std::string model, scene, reachable, target, png, vectors;
  std::vector<std::string> aliases;
  int max_steps = runtime::SearchOptions{}.max_steps;
  uint64_t seed = 0;
  double detect_range = 1.5;  // the command's own: a detector that sees 1.5 m at its best
  bool json = false;
};

// "CounterTop 0.81, because of Sink, Toaster"
std::string explained(const eval::SearchWorld& w, const eval::AreaSearchAgent::RankedArea& r) {
  char p[32];
  std::snprintf(p, sizeof p, " %.2f", r.probability);
  std::string out = w.scene().objects[static_cast<size_t>(r.object)].type + p;
  for (size_t i = 0; i < r.because.size(); ++i)
    out += (i ? ", " : ", because of ") + w.scene().objects[static_cast<size_t>(r.because[i])].type;
  return out;
}

// The first ranking: every known object with its probability and the model's explanation.
void write_ranking(JsonWriter& j, const eval::SearchWorld& w, const eval::AreaSearchAgent& agent) {
  j.key("ranking").begin_array();
  for (const auto& r : agent.first_ranking()) {
    j.begin_object()
        .field("type", w.scene().objects[static_cast<size_t>(r.object)].type)
        .field("probability", r.probability);
    j.key("because").begin_array();
    for (int b : r.because) j.value(w.scene().objects[static_cast<size_t>(b)].type);
    j.end_array().end_object();
  }
  j.end_array();
}

void run_search(const SearchArgs& a) {
  runtime::LabelMapperOptions lo;
  lo.alias_files = a.aliases;
  lo.ai2thor_aliases = true;  // the scenes speak AI2-THOR 5.0
  const runtime::LabelledModel labelled(a.model, a.vectors, lo);
  const runtime::RuntimeModel& model = labelled.model();
  const runtime::LabelMapper& mapper = labelled.mapper();
  const std::string reachable = a.reachable.empty() ? eval::reachable_for_scene(a.scene).string() : a.reachable;
  if (!std::filesystem::exists(reachable))
    throw Error(
        reachable +
        ": no reachable grid there (the AI2-THOR layout puts it in ../reachable beside scenes/; or give --reachable)");
  const eval::SearchWorld world(eval::load_thor_scene(a.scene), runtime::load_thor_reachable(reachable));
  if (world.objects_of_type(a.target).empty())
    throw Error(a.scene + ": no object of type " + a.target + " in this floorplan");
  const auto target = mapper.map(a.target);
  if (target.category < 0)
    throw Error("gnnav search: the target \"" + a.target + "\" does not map onto the model's vocabulary");
  eval::CategoryOf categories;
  for (const auto& o : world.scene().objects)
    if (!categories.count(o.type)) categories[o.type] = mapper.map(o.type).category;

  bool visible = false;
  for (int o : world.objects_of_type(a.target)) visible = visible || !world.hidden(o);
  if (!visible)
    std::fprintf(stderr, "gnnav search: note: every %s in %s is inside a closed container; the search cannot succeed\n",
                 a.target.c_str(), world.scene().name.c_str());
  const auto episode = eval::draw_episode(world, 0, a.target, a.seed, false);
  if (!episode) throw Error(reachable + ": no free cell to start from");
  const eval::DetectorParams params;  // ideal detection: only the range matters
  eval::DetectorSimulator detector(world, params, true);
  detector.set_ideal_range(a.detect_range);
  eval::OrderingInputs in;
  in.world = &world;
  in.target = a.target;
  in.categories = &categories;
  in.seed = episode->seed;
  in.model = &model;
  const auto agent = eval::make_area_agent("gnn", in);
  const auto result = eval::run_episode(world, *episode, *agent, detector, a.max_steps);
  std::vector<std::string> areas;
  for (int o : agent->visited()) areas.push_back(world.scene().objects[static_cast<size_t>(o)].type);
  std::vector<double> probability;
  for (int o : agent->visited())
    for (const auto& r : agent->first_ranking())
      if (r.object == o) {
        probability.push_back(r.probability);
        break;
      }

  if (!a.png.empty())
    runtime::write_search_png(a.png, world.grid(),
                              eval::episode_picture(world, *episode, "gnn", result, agent->known(), agent.get()));
  if (a.json) {
    JsonWriter j(0);
    j.begin_object()
        .field("scene", world.scene().name)
        .field("target", a.target)
        .field("target_category", target.category_name);
    j.field("mapping", runtime::mapping_name(target.how)).field("found", result.success).field("steps", result.steps);
    j.key("areas").begin_array();
    for (const auto& s : areas) j.value(s);
    j.end_array().key("first_ranking_probabilities").begin_array();
    for (double p : probability) j.value(p);
    j.end_array();
    write_ranking(j, world, *agent);
    j.field("path_m", result.path_m)
        .field("shortest_m", episode->shortest_m)
        .field("spl", result.spl)
        .field("seed", a.seed)
        .end_object();
    std::printf("%s\n", j.str().c_str());
    return;
  }
  std::printf("%s: searching for %s (as \"%s\", %s), start cell (%d, %d) heading %d\n", world.scene().name.c_str(),
              a.target.c_str(), target.category_name.c_str(), runtime::mapping_name(target.how),
              episode->start.cell.col, episode->start.cell.row, episode->start.heading);
  std::printf(
      "first ranking of the known furniture (calibrated probability, and the neighbours the model attended to):\n");
  for (size_t i = 0; i < agent->first_ranking().size() && i < 8; ++i)
    std::printf("  %zu. %s\n", i + 1, explained(world, agent->first_ranking()[i]).c_str());
  std::printf("visited:");
  for (size_t i = 0; i < areas.size(); ++i) std::printf("%s %s", i ? "," : "", areas[i].c_str());
  std::printf("\n%s after %d steps and %zu areas (%.2f m driven, shortest %.2f m)\n",
              result.success ? "found" : "not found", result.steps, areas.size(), result.path_m, episode->shortest_m);
}

}  // namespace

void add_search_command(CLI::App& app) {
  auto a = std::make_shared<SearchArgs>();
  auto* cmd = app.add_subcommand("search", std::string(summary_of("search")));
  cmd->add_option("--model", a->model, "The model (.safetensors)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--scene", a->scene, "thor/scenes/FloorPlanN.json")->required()->check(CLI::ExistingFile);
  cmd->add_option("--reachable", a->reachable,
                  "thor/reachable/FloorPlanN.json (default: reachable/ beside the scene's scenes/ folder)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--target", a->target, "The AI2-THOR object type to find, e.g. Knife")->required();
  cmd->add_option("--vectors", a->vectors, "Word-vector cache, for zero-shot label mapping")->check(CLI::ExistingFile);
  cmd->add_option("--aliases", a->aliases, "Alias lists for label mapping")->check(CLI::ExistingFile);
  cmd->add_option("--max-steps", a->max_steps, "Budget of primitive actions, Done included")->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of the start pose")->capture_default_str();
  cmd->add_option("--detect-range", a->detect_range, "Ideal detector range in metres")->capture_default_str();
  cmd->add_option(
      "--png", a->png,
      "Draw the grid, the known objects, the ranked candidates, the path, the visited areas and the target (PNG)");
  cmd->add_flag("--json", a->json, "Print one JSON object: found, steps, areas");
  cmd->callback([a] { run_search(*a); });
}

}  // namespace gnnav::cli
