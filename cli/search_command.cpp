// gnnav search: one object search in a real AI2-THOR floorplan, or in a whole home of four of
// them (--home, sim/home_world.h): one episode of the simulator (sim/search_world.h, run by
// eval/single_search.h) driven by the searcher the robot runs (runtime/search/searcher.h) with
// the learned prior, like the paper's Fig. 4 runs. Ideal detection by default;
// --detector-profile draws detections, false ones too, from a profile's rates. --trace writes
// every frame the searcher saw and what it decided (the replay tests drive Python, serve and ROS
// with it).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>

#include "command_table.h"
#include "commands.h"
#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/eval/search_agents.h"
#include "gnnav/eval/search_benchmark.h"
#include "gnnav/eval/single_search.h"
#include "gnnav/runtime/label_mapper.h"
#include "gnnav/runtime/labelled_model.h"
#include "gnnav/runtime/search_picture.h"
#include "gnnav/runtime/search_session.h"
#include "gnnav/runtime/searcher_setup.h"
#include "gnnav/sim/floorplans.h"
#include "gnnav/sim/search_world.h"
#include "searcher_options.h"

namespace gnnav::cli {

namespace {

struct SearchArgs {
  eval::SingleSearchOptions search;  // the scene, the target, the searcher, the detector, the seed
  std::string model, png, vectors, trace;
  std::vector<std::string> aliases;
  bool json = false;
};

// The label of a searcher area (scene id; detections beyond the known objects by their label).
std::string area_label(const sim::SearchWorld& w, const eval::SearcherAgent& agent, int area) {
  const int o = agent.thor_object(area);
  return o >= 0 ? w.scene().objects[static_cast<size_t>(o)].type : "(found)";
}

// "CounterTop 0.21, because of Sink, Toaster"
std::string explained(const sim::SearchWorld& w, const eval::SearcherAgent& agent, const runtime::Ranked& r) {
  char p[32];
  std::snprintf(p, sizeof p, " %.2f", r.share);
  std::string out = area_label(w, agent, r.object) + p;
  for (size_t i = 0; i < r.because.size(); ++i)
    out += (i ? ", " : ", because of ") + area_label(w, agent, r.because[i].object);
  return out;
}

// The first ranking: every known object with its share, calibrated probability and the model's
// explanation.
void write_ranking(JsonWriter& j, const sim::SearchWorld& w, const eval::SearcherAgent& agent) {
  j.key("ranking").begin_array();
  for (const auto& r : agent.searcher().first_ranking()) {
    j.begin_object()
        .field("type", area_label(w, agent, r.object))
        .field("share", r.share)
        .field("probability", r.probability);
    j.key("because").begin_array();
    for (const auto& b : r.because) j.value(area_label(w, agent, b.object));
    j.end_array().end_object();
  }
  j.end_array();
}

void write_pose(JsonWriter& j, const runtime::OccupancyGrid& g, const runtime::Pose& p) {
  const auto c = g.cell_center(p.cell);
  j.begin_array().value(c[0]).value(c[1]).value(p.heading).end_array();
}

// The trace (docs/runtime.md, "Replaying a search"): the map, the known objects, the target,
// the searcher's options and the detector's rates it was told, then every frame.
std::string trace_json(const sim::SearchWorld& w, const eval::SearcherAgent& agent, const std::string& target) {
  const runtime::SearchMap& map = agent.searcher().map();
  const runtime::OccupancyGrid& g = map.grid();
  JsonWriter j(0);
  j.begin_object().field("scene", w.scene().name).field("target", target);
  j.key("grid").begin_object().field("origin_x", g.origin_x()).field("origin_z", g.origin_z());
  j.field("resolution", g.resolution()).field("width", g.width()).field("height", g.height());
  j.key("cells").begin_array();
  for (runtime::CellState c : g.cells()) j.value(static_cast<int>(c));
  j.end_array();
  if (!w.walls().empty()) {  // a home's walls: they block sight (the searcher's map has them too)
    j.key("walls").begin_array();
    for (char c : w.walls()) j.value(static_cast<int>(c));
    j.end_array();
  }
  j.end_object();
  j.key("known").begin_array();
  for (const runtime::KnownObject& k : map.known()) {
    j.begin_object().field("label", k.label).field("key", k.key).field("parent", k.parent);
    if (!k.room.empty()) j.field("room", k.room);
    j.key("position").begin_array().value(k.position.x()).value(k.position.y()).value(k.position.z()).end_array();
    j.key("box_min").begin_array().value(k.box->min.x()).value(k.box->min.y()).value(k.box->min.z()).end_array();
    j.key("box_max").begin_array().value(k.box->max.x()).value(k.box->max.y()).value(k.box->max.z()).end_array();
    j.end_object();
  }
  j.end_array();
  const runtime::DetectorRates& r = map.target_rates();
  j.key("detector").begin_object().field("true_positive", r.true_positive).field("false_positive", r.false_positive);
  j.field("range_m", r.range_m).field("hard_range", r.hard_range).end_object();
  const runtime::SearcherOptions& o = agent.searcher().options();
  j.key("options").begin_object();
  for (const auto& opt : runtime::searcher_option_table(o)) j.field(opt.name, opt.value);
  j.end_object();
  j.key("frames").begin_array();
  for (const eval::TraceStep& t : agent.trace()) {
    j.begin_object().key("pose");
    write_pose(j, g, t.pose);
    j.key("detections").begin_array();
    for (const auto& d : t.detections) {
      j.begin_object().field("label", d.type);
      j.key("position").begin_array().value(d.xz[0]).value(d.y).value(d.xz[1]).end_array().end_object();
    }
    j.end_array().field("phase", runtime::phase_name(t.decision.phase));
    j.field("action", t.decision.action ? runtime::action_name(*t.decision.action) : "");
    j.key("goal");
    write_pose(j, g, t.decision.goal);
    j.end_object();
  }
  j.end_array().end_object();
  return j.str() + "\n";
}

// What one search did, for its printing.
struct SearchOutcome {
  const sim::SearchWorld& world;
  const eval::SearcherAgent& agent;
  const sim::Episode& episode;
  const sim::EpisodeResult& result;
  const runtime::LabelMapping& target;
  std::string detection;
};

// The areas visited, by label, each with its share in the first ranking.
std::vector<std::pair<std::string, double>> visited_areas(const SearchOutcome& o) {
  std::vector<std::pair<std::string, double>> out;
  for (int v : o.agent.searcher().visited()) {
    double share = 0;
    for (const auto& r : o.agent.searcher().first_ranking())
      if (r.object == v) share = r.share;
    out.emplace_back(area_label(o.world, o.agent, v), share);
  }
  return out;
}

void print_search_json(const SearchArgs& a, const SearchOutcome& o) {
  const auto areas = visited_areas(o);
  JsonWriter j(0);
  j.begin_object()
      .field("scene", o.world.scene().name)
      .field("target", a.search.target)
      .field("target_category", o.target.category_name);
  j.field("mapping", runtime::mapping_name(o.target.how))
      .field("found", o.result.success)
      .field("steps", o.result.steps);
  j.key("areas").begin_array();
  for (const auto& [label, share] : areas) j.value(label);
  j.end_array().key("first_ranking_shares").begin_array();
  for (const auto& [label, share] : areas) j.value(share);
  j.end_array();
  write_ranking(j, o.world, o.agent);
  j.field("path_m", o.result.path_m)
      .field("shortest_m", o.episode.shortest_m)
      .field("spl", o.result.spl)
      .field("seed", a.search.seed)
      .field("detection", o.detection)
      .end_object();
  std::printf("%s\n", j.str().c_str());
}

void print_search_text(const SearchArgs& a, const SearchOutcome& o) {
  const auto areas = visited_areas(o);
  std::printf("%s: searching for %s (as \"%s\", %s), start cell (%d, %d) heading %d\n", o.world.scene().name.c_str(),
              a.search.target.c_str(), o.target.category_name.c_str(), runtime::mapping_name(o.target.how),
              o.episode.start.cell.col, o.episode.start.cell.row, o.episode.start.heading);
  std::printf(
      "first ranking of the known furniture (the share of where the target rests, and the neighbours the model "
      "attended to):\n");
  const auto& first = o.agent.searcher().first_ranking();
  for (size_t i = 0; i < first.size() && i < 8; ++i)
    std::printf("  %zu. %s\n", i + 1, explained(o.world, o.agent, first[i]).c_str());
  std::printf("visited:");
  for (size_t i = 0; i < areas.size(); ++i) std::printf("%s %s", i ? "," : "", areas[i].first.c_str());
  std::printf("\n%s after %d steps and %zu areas (%.2f m driven, shortest %.2f m)\n",
              o.result.success ? "found" : "not found", o.result.steps, areas.size(), o.result.path_m,
              o.episode.shortest_m);
}

void run_search(const SearchArgs& a) {
  runtime::LabelMapperOptions lo;
  lo.alias_files = a.aliases;
  lo.ai2thor_aliases = true;  // the scenes speak AI2-THOR 5.0
  const runtime::LabelledModel labelled(a.model, a.vectors, lo);
  eval::SingleSearchOptions o = a.search;
  o.keep_trace = !a.trace.empty();
  const eval::SingleSearch s = eval::run_single_search(o, labelled.model(), labelled.mapper());
  if (!s.target_visible)
    std::fprintf(stderr, "gnnav search: note: every %s in %s is inside a closed container; the search cannot succeed\n",
                 a.search.target.c_str(), s.world->scene().name.c_str());
  if (!a.trace.empty()) write_file_atomically(a.trace, trace_json(*s.world, *s.agent, a.search.target));
  if (!a.png.empty())
    runtime::write_search_png(
        a.png, s.world->grid(),
        eval::episode_picture(*s.world, s.episode, "gnn", s.result, s.agent->known(), s.agent.get()));
  const SearchOutcome out{*s.world, *s.agent, s.episode,
                          s.result, s.target, a.search.detector_profile.empty() ? "ideal" : a.search.detector_profile};
  if (a.json)
    print_search_json(a, out);
  else
    print_search_text(a, out);
}

}  // namespace

void add_search_command(CLI::App& app) {
  auto a = std::make_shared<SearchArgs>();
  auto* cmd = app.add_subcommand("search", std::string(summary_of("search")));
  cmd->add_option("--model", a->model, "The model (.safetensors)")->required()->check(CLI::ExistingFile);
  auto* scene = cmd->add_option("--scene", a->search.scene, "thor/scenes/FloorPlanN.json")->check(CLI::ExistingFile);
  auto* home =
      cmd->add_option("--home", a->search.home,
                      "Search a whole home instead: N (1-30) is the kitchen FloorPlanN, the living room "
                      "FloorPlan(200+N), the bedroom (300+N) and the bathroom (400+N) around a corridor "
                      "(docs/eval.md); needs --data; --max-steps is 300 and --prior-weight 0.5 there unless given")
          ->check(CLI::Range(1, 30));
  cmd->add_option("--data", a->search.data, "With --home: the AI2-THOR data directory (../shared/data/thor)")
      ->check(CLI::ExistingDirectory);
  scene->excludes(home);
  home->excludes(scene);
  cmd->add_option("--reachable", a->search.reachable,
                  "thor/reachable/FloorPlanN.json (default: reachable/ beside the scene's scenes/ folder)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--target", a->search.target, "The AI2-THOR object type to find, e.g. Knife")->required();
  cmd->add_option("--vectors", a->vectors, "Word-vector cache, for zero-shot label mapping")->check(CLI::ExistingFile);
  cmd->add_option("--aliases", a->aliases, "Alias lists for label mapping")->check(CLI::ExistingFile);
  add_searcher_options(*cmd, a->search.searcher);
  add_room_options(*cmd, a->search.room_vectors, a->search.rooms);
  cmd->add_option("--detector-profile", a->search.detector_profile,
                  "Noisy detection drawn from this profile's rates (CSV: class, TP_rate, FP_rate, dist; e.g. "
                  "thor/cos_pomdp/detector_params.csv), false positives included; the searcher is told the same rates")
      ->check(CLI::ExistingFile);
  cmd->add_option("--trace", a->trace, "Write every frame (pose, detections) and the searcher's decision here (JSON)");
  cmd->add_option("--seed", a->search.seed, "Seed of the start pose")->capture_default_str();
  cmd->add_option("--detect-range", a->search.ideal_range_m,
                  "The ideal detector's range in metres (without --detector-profile)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option(
      "--png", a->png,
      "Draw the grid, the known objects, the ranked candidates, the path, the visited areas and the target (PNG)");
  cmd->add_flag("--json", a->json, "Print one JSON object: found, steps, areas");
  cmd->callback([a, cmd] {
    if (a->search.home == 0 && a->search.scene.empty()) throw CLI::RequiredError("--scene or --home");
    if (a->search.home > 0) apply_home_defaults(*cmd, a->search.searcher, a->search.room_vectors);
    if (a->search.home > 0 && a->search.data.empty()) throw CLI::RequiredError("--data (with --home)");
    run_search(*a);
  });
}

}  // namespace gnnav::cli
