// gnnav search: one object search in a real AI2-THOR floorplan with ideal detections, driven
// by the runtime's SearchSession and the grid planner, like the paper's Fig. 4 runs.
#include <cmath>
#include <cstdio>
#include <optional>

#include "commands.h"
#include "gnnav/common/error.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/common/random.h"
#include "gnnav/eval/thor_scene.h"
#include "gnnav/runtime/grid_planner.h"
#include "gnnav/runtime/label_mapper.h"
#include "gnnav/runtime/search_picture.h"
#include "gnnav/runtime/search_session.h"

namespace gnnav::cli {

namespace {

struct SearchArgs {
  std::string model, scene, reachable, target, png, vectors;
  std::vector<std::string> aliases;
  int max_steps = 100;
  uint64_t seed = 0;
  double detect_range = 1.5;
  bool json = false;
};

constexpr double kPi = 3.14159265358979323846;

// Ideal detection: every object that is not furniture, within range, inside the 90 degree
// field of view of the heading, and not inside a closed container. No occlusion test: on the
// 0.25 m reachable grid, furniture cells would hide everything standing on the furniture
// (issue 5's simulator models visibility properly).
std::vector<int> detect(const eval::ThorScene& scene, const runtime::OccupancyGrid& grid, const runtime::Pose& pose, double range) {
  const auto c = grid.cell_center(pose.cell);
  const double heading = pose.heading * kPi / 4;  // 0 = +x, counter-clockwise towards +z
  std::vector<int> seen;
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
    const auto& o = scene.objects[static_cast<size_t>(i)];
    if (o.stationary()) continue;
    const double dx = o.position.x() - c[0], dz = o.position.z() - c[1];
    const double d = std::hypot(dx, dz);
    if (d > range) continue;
    double diff = std::atan2(dz, dx) - heading;
    while (diff > kPi) diff -= 2 * kPi;
    while (diff < -kPi) diff += 2 * kPi;
    if (d > 0.3 && std::abs(diff) > kPi / 4) continue;
    if (o.parent >= 0) {
      const auto& p = scene.objects[static_cast<size_t>(o.parent)];
      if (p.openable && !p.is_open) continue;
    }
    seen.push_back(i);
  }
  return seen;
}

void run_search(const SearchArgs& a) {
  const runtime::RuntimeModel model = runtime::RuntimeModel::load(a.model);
  std::optional<models::WordVectors> vectors;
  if (!a.vectors.empty()) vectors = models::WordVectors::load(a.vectors);
  runtime::LabelMapperOptions lo;
  lo.alias_files = a.aliases;
  lo.ai2thor_aliases = true;  // the scenes speak AI2-THOR 5.0
  const runtime::LabelMapper mapper(model, vectors ? &*vectors : nullptr, lo);
  const eval::ThorScene scene = eval::load_thor_scene(a.scene);
  const runtime::OccupancyGrid grid = runtime::load_thor_reachable(a.reachable);
  const auto target = mapper.map(a.target);
  if (target.category < 0) throw Error("gnnav search: the target \"" + a.target + "\" does not map onto the model's vocabulary");
  bool present = false;
  for (const auto& o : scene.objects) present = present || o.type == a.target;
  if (!present) throw Error(a.scene + ": no object of type " + a.target + " in this floorplan");

  // The robot knows the furniture: the scene's stationary objects, mapped onto the vocabulary.
  runtime::SceneGraph known;
  std::vector<int> thor_of;  // scene object id -> THOR object index
  std::vector<int> known_id(scene.objects.size(), -1);
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
    const auto& o = scene.objects[static_cast<size_t>(i)];
    if (!o.stationary()) continue;
    runtime::SceneObject so;
    so.label = o.type;
    so.category = mapper.map(o.type).category;
    so.position = o.position;
    so.stationary = true;
    so.parent = o.parent >= 0 ? known_id[static_cast<size_t>(o.parent)] : -1;
    known_id[static_cast<size_t>(i)] = known.add(so);
    thor_of.push_back(i);
  }
  runtime::SearchSession session(model, known, target.category, {a.max_steps, 0});
  const runtime::GridPlanner planner(grid);

  // A reproducible start: a random free cell and heading.
  Rng rng(a.seed);
  std::vector<runtime::Cell> free_cells;
  for (int r = 0; r < grid.height(); ++r)
    for (int c = 0; c < grid.width(); ++c)
      if (grid.free({c, r})) free_cells.push_back({c, r});
  if (free_cells.empty()) throw Error(a.reachable + ": no reachable cell");
  runtime::Pose pose{free_cells[rng.below(free_cells.size())], static_cast<int>(rng.below(8))};
  std::vector<runtime::Cell> path{pose.cell};
  std::vector<std::string> areas;
  std::vector<double> area_probability;
  std::vector<bool> reported(scene.objects.size(), false);
  std::vector<runtime::Ranked> first_ranking;
  while (auto area = session.next_area()) {
    if (first_ranking.empty()) first_ranking = session.ranking();
    const auto& obj = session.scene().object(area->object);
    const int remaining = a.max_steps - session.steps();
    runtime::ViewpointOptions vo;
    vo.require_line_of_sight = false;  // objects stand on furniture cells the grid calls occupied
    const auto plan = planner.plan_to_viewpoint(pose, {obj.position.x(), obj.position.z()}, vo);
    areas.push_back(obj.label);
    area_probability.push_back(area->probability);
    if (!plan.found()) {
      session.observe({});
      continue;
    }
    const int steps = std::min<int>(static_cast<int>(plan.actions.size()), remaining);
    for (int k = 1; k <= steps; ++k) path.push_back(plan.states[static_cast<size_t>(k)].cell);
    pose = plan.states[static_cast<size_t>(steps)];
    session.record_steps(steps);
    if (steps < static_cast<int>(plan.actions.size())) break;  // out of budget on the way
    std::vector<runtime::Detection> ds;
    for (int i : detect(scene, grid, pose, a.detect_range)) {
      if (reported[static_cast<size_t>(i)]) continue;
      reported[static_cast<size_t>(i)] = true;
      const auto& o = scene.objects[static_cast<size_t>(i)];
      ds.push_back(runtime::Detection{o.type, mapper.map(o.type).category, o.position, false,
                                      o.parent >= 0 ? known_id[static_cast<size_t>(o.parent)] : -1});
    }
    if (session.observe(ds)) break;
  }
  if (!a.png.empty()) {
    runtime::SearchPicture pic;
    pic.path = path;
    const auto& sg = session.scene();
    pic.objects.resize(static_cast<size_t>(sg.size()));
    for (int id = 0; id < sg.size(); ++id) {
      const auto& o = sg.object(id);
      pic.objects[static_cast<size_t>(id)].cell = grid.world_to_cell(o.position.x(), o.position.z());
      pic.objects[static_cast<size_t>(id)].label = o.label;
    }
    for (size_t r = 0; r < first_ranking.size(); ++r) {
      auto& po = pic.objects[static_cast<size_t>(first_ranking[r].object)];
      po.probability = first_ranking[r].probability;
      po.rank = static_cast<int>(r) + 1;
    }
    for (size_t v = 0; v < session.visited().size(); ++v) pic.objects[static_cast<size_t>(session.visited()[v])].visit = static_cast<int>(v) + 1;
    for (const auto& o : scene.objects)
      if (o.type == a.target) pic.targets.push_back(grid.world_to_cell(o.position.x(), o.position.z()));
    pic.title = scene.name + ": " + a.target + (session.found() ? " found" : " not found") + " after " +
                std::to_string(session.steps()) + " steps, " + std::to_string(areas.size()) + " areas";
    runtime::write_search_png(a.png, grid, pic);
  }
  if (a.json) {
    JsonWriter j(0);
    j.begin_object().field("scene", scene.name).field("target", a.target).field("target_category", target.category_name);
    j.field("mapping", runtime::mapping_name(target.how)).field("found", session.found()).field("steps", session.steps());
    j.key("areas").begin_array();
    for (const auto& s : areas) j.value(s);
    j.end_array().key("probabilities").begin_array();
    for (double p : area_probability) j.value(p);
    j.end_array().field("seed", a.seed).end_object();
    std::printf("%s\n", j.str().c_str());
    return;
  }
  std::printf("%s: searching for %s (as \"%s\", %s), start cell (%d, %d) heading %d\n", scene.name.c_str(), a.target.c_str(),
              target.category_name.c_str(), runtime::mapping_name(target.how), path.front().col, path.front().row, pose.heading);
  for (size_t i = 0; i < areas.size(); ++i) std::printf("  %zu. %-20s p=%.3f\n", i + 1, areas[i].c_str(), area_probability[i]);
  std::printf("%s after %d steps and %zu areas\n", session.found() ? "found" : "not found", session.steps(), areas.size());
}

}  // namespace

void add_search_command(CLI::App& app) {
  auto a = std::make_shared<SearchArgs>();
  auto* cmd = app.add_subcommand("search", "Search for an object in an AI2-THOR floorplan with ideal detections");
  cmd->add_option("--model", a->model, "The model (.safetensors)")->required()->check(CLI::ExistingFile);
  cmd->add_option("--scene", a->scene, "thor/scenes/FloorPlanN.json")->required()->check(CLI::ExistingFile);
  cmd->add_option("--reachable", a->reachable, "thor/reachable/FloorPlanN.json")->required()->check(CLI::ExistingFile);
  cmd->add_option("--target", a->target, "The AI2-THOR object type to find, e.g. Knife")->required();
  cmd->add_option("--vectors", a->vectors, "Word-vector cache, for zero-shot label mapping")->check(CLI::ExistingFile);
  cmd->add_option("--aliases", a->aliases, "Alias lists for label mapping")->check(CLI::ExistingFile);
  cmd->add_option("--max-steps", a->max_steps, "Budget of primitive actions")->capture_default_str();
  cmd->add_option("--seed", a->seed, "Seed of the start pose")->capture_default_str();
  cmd->add_option("--detect-range", a->detect_range, "Ideal detector range in metres")->capture_default_str();
  cmd->add_option("--png", a->png, "Draw the grid, the known objects, the ranked candidates, the path, the visited areas and the target (PNG)");
  cmd->add_flag("--json", a->json, "Print one JSON object: found, steps, areas");
  cmd->callback([a] { run_search(*a); });
}

}  // namespace gnnav::cli
