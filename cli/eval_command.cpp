// `gnnav eval`: the evaluations on real AI2-THOR data.
//   linkpred-thor   zero-shot link prediction against the floorplans' own object layout
#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "command_table.h"
#include "commands.h"
#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/dataset/graph_builder.h"
#include "gnnav/dataset/graph_file.h"
#include "gnnav/eval/goal_benchmark.h"
#include "gnnav/eval/instruction_benchmark.h"
#include "gnnav/eval/linkpred_thor.h"
#include "gnnav/eval/prior_benchmark.h"
#include "gnnav/eval/search_benchmark.h"
#include "gnnav/models/word_vectors.h"
#include "gnnav/runtime/goal_parser.h"
#include "gnnav/runtime/labelled_model.h"
#include "gnnav/sim/thor_links.h"
#include "searcher_options.h"

namespace gnnav::cli {
namespace {

namespace fs = std::filesystem;

struct LinkPredThorArgs {
  std::string model, data, graph, report, markdown, vectors;
  std::vector<std::string> aliases;
  dataset::GraphBuildOptions graph_build;  // --counts and --predicates, when there is no --graph
  eval::LinkPredThorOptions options;
  bool no_katz = false, quiet = false, no_thor_aliases = false;
};

// The 120 floorplans, in numeric order (FloorPlan1 .. FloorPlan430).
std::vector<sim::ThorScene> load_floorplans(const fs::path& data) {
  const fs::path dir = data / "scenes";
  if (!fs::is_directory(dir))
    throw Error(dir.string() + ": not a directory (expected --data to be ../shared/data/thor)");
  std::vector<std::pair<int, fs::path>> files;
  for (const auto& e : fs::directory_iterator(dir)) {
    const std::string stem = e.path().stem().string();
    if (e.path().extension() != ".json" || sim::room_type_of(stem).empty()) continue;
    files.emplace_back(std::stoi(stem.substr(9)), e.path());
  }
  std::sort(files.begin(), files.end());
  if (files.empty()) throw Error(dir.string() + ": no FloorPlanN.json files");
  std::vector<sim::ThorScene> scenes;
  for (const auto& [n, p] : files) scenes.push_back(sim::load_thor_scene(p));
  return scenes;
}

// The report as JSON at `report` with the Markdown beside it (.md), or the Markdown alone at
// `markdown`; both written atomically.
void write_reports(const std::string& report, const std::string& markdown, const std::string& json,
                   const std::string& md) {
  if (!report.empty()) {
    write_file_atomically(report, json);
    write_file_atomically(!markdown.empty() ? markdown : fs::path(report).replace_extension(".md").string(), md);
  } else if (!markdown.empty()) {
    write_file_atomically(markdown, md);
  }
}

void run_linkpred_thor(const LinkPredThorArgs& a) {
  runtime::LabelMapperOptions lo;
  lo.alias_files = a.aliases;
  lo.ai2thor_aliases = !a.no_thor_aliases;
  const runtime::LabelledModel labelled(a.model, a.vectors, lo);
  const runtime::RuntimeModel& model = labelled.model();
  const runtime::LabelMapper& mapper = labelled.mapper();
  const auto scenes = load_floorplans(a.data);
  const auto truth = sim::thor_link_truth(scenes);

  // The VG graph: a graph file as `gnnav graph` wrote it, or count tables built the same way
  // (the defaults of `gnnav graph --counts`), by default the VG counts between THOR classes.
  dataset::CooccurrenceGraph vg;
  if (!a.graph.empty()) {
    vg = dataset::load_graph(dataset::resolve_graph_path(a.graph));
  } else {
    dataset::GraphBuildOptions go = a.graph_build;
    if (go.count_files.empty())
      go.count_files = {(fs::path(a.data) / ".." / "vg" / "vg_thor101_pair_counts.tsv").lexically_normal().string()};
    go.progress = false;
    vg = dataset::build_cooccurrence_graph(go).graph;
  }
  eval::LinkPredThorOptions eo = a.options;
  if (a.no_katz) eo.katz = false;
  const auto report = eval::evaluate_linkpred_thor(model, mapper, scenes, truth, vg, eo);
  const std::string md = eval::linkpred_thor_markdown(report);
  write_reports(a.report, a.markdown, eval::linkpred_thor_json(report), md);
  if (!a.quiet) std::printf("%s", md.c_str());
}

// "a,b,c": a list option's default as --help shows it and split_list() reads it back.
std::string comma_list(const std::vector<std::string>& items) {
  std::string s;
  for (const auto& item : items) s += (s.empty() ? "" : ",") + item;
  return s;
}

struct SearchArgs {
  std::string model, data, report, markdown;
  eval::SearchBenchmarkOptions options;
  std::string methods = comma_list(options.methods);
  bool quiet = false;
};

std::vector<std::string> split_list(const std::string& s) {
  std::vector<std::string> out;
  size_t b = 0;
  while (b <= s.size()) {
    const size_t c = s.find(',', b);
    const std::string item = s.substr(b, c == std::string::npos ? std::string::npos : c - b);
    if (!item.empty()) out.push_back(item);
    if (c == std::string::npos) break;
    b = c + 1;
  }
  return out;
}

void run_search_eval(SearchArgs a) {
  const runtime::RuntimeModel model = runtime::RuntimeModel::load(a.model);
  a.options.methods = split_list(a.methods);
  if (a.options.methods.empty()) throw Error("eval search: --methods names no method");
  a.options.progress = !a.quiet;
  const auto report = eval::run_search_benchmark(model, a.data, a.options);
  const std::string md = eval::search_benchmark_markdown(report);
  write_reports(a.report, a.markdown, eval::search_benchmark_json(report), md);
  if (!a.quiet) std::printf("%s", md.c_str());
}

struct PriorArgs {
  std::string model, data, report, markdown, png;
  eval::PriorBenchmarkOptions options;
  std::string orderings = comma_list(options.orderings);
  bool quiet = false;
};

void run_prior_eval(PriorArgs a) {
  const runtime::RuntimeModel model = runtime::RuntimeModel::load(a.model);
  a.options.orderings = split_list(a.orderings);
  if (a.options.orderings.empty()) throw Error("eval prior: --orderings names no ordering");
  const auto report = eval::run_prior_benchmark(model, a.data, a.options);
  const std::string md = eval::prior_benchmark_markdown(report);
  write_reports(a.report, a.markdown, eval::prior_benchmark_json(report), md);
  if (a.png.empty() && !a.report.empty()) a.png = std::filesystem::path(a.report).replace_extension(".png").string();
  if (!a.png.empty()) {
    std::vector<std::pair<std::string, eval::Reliability>> curves;
    for (const auto& o : a.options.orderings)
      if (o != "shuffle" && o != "truth") curves.emplace_back(o, report.calibration.at(o));
    eval::write_reliability_chart(a.png, curves);
  }
  if (!a.quiet) std::printf("%s", md.c_str());
}

struct InstructionArgs {
  std::string model, goal_model, data, report, markdown;
  eval::InstructionBenchmarkOptions options;
  bool quiet = false;
};

void run_instruction_eval(InstructionArgs a) {
  const runtime::RuntimeModel model = runtime::RuntimeModel::load(
      a.model.empty() ? build_model("link-thor101.safetensors", "scripts/build.sh trains it; or give --model")
                      : a.model);
  runtime::GoalParser parser = runtime::GoalParser::load(
      a.goal_model.empty() ? build_model("goal-parser.safetensors", "scripts/build.sh trains it; or give --goal-model")
                           : a.goal_model);
  a.options.progress = !a.quiet;
  const auto report = eval::run_instruction_benchmark(model, parser, a.data, a.options);
  const std::string md = eval::instruction_benchmark_markdown(report);
  write_reports(a.report, a.markdown, eval::instruction_benchmark_json(report), md);
  if (!a.quiet) std::printf("%s", md.c_str());
}

struct GoalEvalArgs {
  std::string set, model, vectors, report, markdown;
  bool quiet = false;
};

void run_goal_eval(const GoalEvalArgs& a) {
  const auto cases = eval::read_goal_cases(a.set);  // a malformed set fails before any model is read
  std::optional<models::WordVectors> vectors;
  if (!a.vectors.empty()) vectors = models::WordVectors::load(a.vectors);
  runtime::GoalParser parser = runtime::GoalParser::load(
      a.model.empty() ? build_model("goal-parser.safetensors", "scripts/build.sh trains it; or give --model") : a.model,
      vectors ? &*vectors : nullptr);
  const auto report = eval::run_goal_benchmark(parser, cases, fs::path(a.set).filename().string());
  const std::string md = eval::goal_benchmark_markdown(report);
  write_reports(a.report, a.markdown, eval::goal_benchmark_json(report), md);
  if (!a.quiet) std::printf("%s", md.c_str());
}

// The options every THOR evaluation has: a model file that must exist, and the data directory.
void required_model_option(CLI::App& c, std::string& model, const std::string& help) {
  c.add_option("--model", model, help)->required()->check(CLI::ExistingFile);
}
// Where the report goes: JSON at --report with its Markdown (`what`: "table" or "tables") beside
// it, or the Markdown at --markdown.
void report_options(CLI::App& c, std::string& report, std::string& markdown, const std::string& what) {
  c.add_option("--report", report, "Write the report as JSON here (and the " + what + " as Markdown beside it, .md)");
  c.add_option("--markdown", markdown, "Write the Markdown " + what + " here instead");
}
void thor_data_option(CLI::App& c, std::string& data, const std::string& help) {
  c.add_option("--data", data, help)->required()->check(CLI::ExistingDirectory);
}

void add_eval_linkpred_thor(CLI::App& eval_cmd) {
  auto a = std::make_shared<LinkPredThorArgs>();
  auto* lp = eval_cmd.add_subcommand(
      "linkpred-thor", "Zero-shot link prediction: a VG-trained model against the AI2-THOR floorplans' layout");
  required_model_option(*lp, a->model, "The model (.safetensors), trained on VG graphs only");
  thor_data_option(*lp, a->data, "The AI2-THOR data directory (../shared/data/thor: scenes/FloorPlanN.json)");
  lp->add_option("--graph", a->graph,
                 "The VG graph the model was trained on (a `gnnav graph` output); default: built from --counts")
      ->check(CLI::ExistingPath);
  lp->add_option("--counts", a->graph_build.count_files,
                 "VG count tables for the graph (default: DATA/../vg/vg_thor101_pair_counts.tsv)")
      ->check(CLI::ExistingFile);
  lp->add_option("--predicates", a->graph_build.predicates,
                 "Predicates counted when building from --counts, as in `gnnav graph`")
      ->capture_default_str();
  lp->add_option("--vectors", a->vectors,
                 "Word-vector cache: map types the model lacks to the nearest category by GloVe (off by default: a "
                 "wrong guess is worse than leaving the type out)")
      ->check(CLI::ExistingFile);
  lp->add_option("--aliases", a->aliases, "Alias lists for label mapping")->check(CLI::ExistingFile);
  report_options(*lp, a->report, a->markdown, "tables");
  lp->add_option("--seed", a->options.seed, "Seed of the balanced samples")->capture_default_str();
  lp->add_flag("--no-katz", a->no_katz, "Skip the Katz baseline");
  lp->add_flag("--no-thor-aliases", a->no_thor_aliases,
               "Do not use the built-in AI2-THOR 5.0 type aliases (DiningTable -> tabletop, ...)");
  lp->add_flag("-q,--quiet", a->quiet, "Print nothing (write the report only)");
  lp->callback([a] { run_linkpred_thor(*a); });
}

void add_eval_search(CLI::App& eval_cmd) {
  auto s = std::make_shared<SearchArgs>();
  auto* sc = eval_cmd.add_subcommand(
      "search",
      "Object search in the AI2-THOR floorplans: every method on the same episodes, SR and SPL per room type");
  required_model_option(*sc, s->model, "The model (.safetensors) for the gnn method");
  thor_data_option(*sc, s->data, "The AI2-THOR data directory (../shared/data/thor)");
  sc->add_option("--set", s->options.set,
                 "Episodes: cos or all (COS-POMDP's targets, or every pickupable type) and a floorplan range: cos21-30 "
                 "(the test set), cos1-20 (to tune), all1-30")
      ->capture_default_str();
  sc->add_option("--homes", s->options.homes,
                 "Whole homes instead (docs/eval.md, \"Whole homes\"): the same cos or all and a range of homes, "
                 "cos21-30 (the test set), cos1-20 (to tune); home N is FloorPlanN, 200+N, 300+N and 400+N around a "
                 "corridor. Unless given, --max-steps is 300 and --prior-weight 0.5 there (chosen on homes 1-20)");
  sc->add_option("--methods", s->methods,
                 "Comma-separated methods: the product's searcher with a prior (gnn, the product; gnn-prior, "
                 "gnn-noupdate, shuffle, nearest, vg-count, vg-support, popular, oracle, truth, room-first), and "
                 "random, greedy, target-pomdp, cos-pomdp, cos-pomdp-est")
      ->capture_default_str();
  sc->add_option(
        "--confirm", s->options.confirmations,
        "Confirmation guard on every method: Done only after this many sightings of the target in reach (0: no guard)")
      ->capture_default_str();
  sc->add_option("--vectors", s->options.vectors,
                 "Word-vector cache: map types the model lacks to the nearest category by GloVe (off by default)")
      ->check(CLI::ExistingFile);
  sc->add_option("--counts", s->options.counts,
                 "vg-count's VG count table (default: DATA/../vg/vg_thor101_pair_counts.tsv)")
      ->check(CLI::ExistingFile);
  sc->add_option(
        "--support-counts", s->options.support_counts,
        "vg-support's subject-predicate-object count table (default: DATA/../vg/vg150_train_triplet_counts.tsv)")
      ->check(CLI::ExistingFile);
  add_searcher_options(*sc, s->options.searcher);
  add_room_options(*sc, s->options.room_vectors, s->options.rooms);
  sc->add_option("--detector-profile", s->options.detector_profile,
                 "The detector's rates per room type and class, CSV (default: DATA/cos_pomdp/detector_params.csv)")
      ->check(CLI::ExistingFile);
  sc->add_option("--bootstrap", s->options.bootstrap, "Resamples of the paired intervals")->capture_default_str();
  sc->add_option("--starts", s->options.starts, "Start poses per (floorplan, target)")->capture_default_str();
  sc->add_flag("--ideal", s->options.ideal_detection,
               "Ideal detection: everything in view within range, no false positives");
  sc->add_option("--seed", s->options.seed, "Seed of the start poses and the detector noise")->capture_default_str();
  sc->add_option("--threads", s->options.threads, "Worker threads (0: one per core)")->capture_default_str();
  report_options(*sc, s->report, s->markdown, "table");
  sc->add_option("--png-dir", s->options.png_dir, "Draw the first episode of each room type and method here (PNG)");
  sc->add_flag("-q,--quiet", s->quiet, "No progress and no table on the terminal");
  sc->callback([s, sc] {
    if (!s->options.homes.empty()) apply_home_defaults(*sc, s->options.searcher, s->options.room_vectors);
    run_search_eval(*s);
  });
}

void add_eval_prior(CLI::App& eval_cmd) {
  auto p = std::make_shared<PriorArgs>();
  auto* pc = eval_cmd.add_subcommand(
      "prior",
      "The prior on its own: how each ordering ranks the furniture a pickupable type sits on (hit@1, hit@3, MRR)");
  required_model_option(*pc, p->model, "The model (.safetensors) for the gnn ordering");
  thor_data_option(*pc, p->data, "The AI2-THOR data directory (../shared/data/thor)");
  pc->add_option("--floorplans", p->options.floorplans,
                 "Floorplans LO-HI of each room type: 21-30 is the test set, 1-20 is for tuning")
      ->capture_default_str();
  pc->add_option("--orderings", p->orderings,
                 "Comma-separated orderings: gnn, shuffle, nearest, vg-count, vg-support, popular, oracle, truth")
      ->capture_default_str();
  pc->add_option("--shuffle-draws", p->options.shuffle_draws, "Random orders averaged for shuffle")
      ->capture_default_str();
  pc->add_option("--seed", p->options.seed, "Seed of the start poses (nearest), as eval search's")
      ->capture_default_str();
  pc->add_option("--vectors", p->options.vectors,
                 "Word-vector cache: map types the model lacks to the nearest category by GloVe (off by default)")
      ->check(CLI::ExistingFile);
  pc->add_option("--counts", p->options.counts,
                 "vg-count's VG count table (default: DATA/../vg/vg_thor101_pair_counts.tsv)")
      ->check(CLI::ExistingFile);
  pc->add_option(
        "--support-counts", p->options.support_counts,
        "vg-support's subject-predicate-object count table (default: DATA/../vg/vg150_train_triplet_counts.tsv)")
      ->check(CLI::ExistingFile);
  report_options(*pc, p->report, p->markdown, "table");
  pc->add_option("--png", p->png, "Draw the shares' reliability diagram here (default: beside --report, .png)");
  pc->add_flag("-q,--quiet", p->quiet, "No table on the terminal");
  pc->callback([p] { run_prior_eval(*p); });
}

void add_eval_instructions(CLI::App& eval_cmd) {
  auto in = std::make_shared<InstructionArgs>();
  auto* ic = eval_cmd.add_subcommand(
      "instructions", "The four household tasks in the 30 kitchens: navigation and execution success (Table II)");
  ic->add_option("--model", in->model,
                 "The link-prediction model for the searches (default: the build's link-thor101.safetensors)")
      ->check(CLI::ExistingFile);
  ic->add_option("--goal-model", in->goal_model, "The goal parser (default: the build's goal-parser.safetensors)")
      ->check(CLI::ExistingFile);
  thor_data_option(*ic, in->data, "The AI2-THOR data directory (../shared/data/thor)");
  ic->add_option("--per-kitchen", in->options.per_kitchen, "(target, subject) pairs per kitchen and task")
      ->capture_default_str();
  ic->add_option("--search-steps", in->options.search_steps, "Actions per search")->capture_default_str();
  ic->add_option("--seed", in->options.seed, "Seed of the pairs and the start poses")->capture_default_str();
  ic->add_option("--report", in->report, "Write the report as JSON here (and the table as Markdown beside it, .md)");
  ic->add_flag("-q,--quiet", in->quiet, "No progress and no table on the terminal");
  ic->callback([in] { run_instruction_eval(*in); });
}

void add_eval_goals(CLI::App& eval_cmd) {
  auto g = std::make_shared<GoalEvalArgs>();
  auto* gc = eval_cmd.add_subcommand(
      "goals", "The goal parser against sentences with known goals: exact-goal and per-slot accuracy per task");
  gc->add_option("--set", g->set,
                 "TSV of sentence, action, object, subject (train/data/goal_natural_eval.tsv: natural requests, never "
                 "trained on)")
      ->required()
      ->check(CLI::ExistingFile);
  gc->add_option("--model", g->model, "The goal parser (default: the build's goal-parser.safetensors)")
      ->check(CLI::ExistingFile);
  gc->add_option("--vectors", g->vectors, "Word vectors for words the parser has not seen")->check(CLI::ExistingFile);
  report_options(*gc, g->report, g->markdown, "table");
  gc->add_flag("-q,--quiet", g->quiet, "No table on the terminal");
  gc->callback([g] { run_goal_eval(*g); });
}

}  // namespace

void add_eval_command(CLI::App& app) {
  auto* eval_cmd = app.add_subcommand("eval", std::string(summary_of("eval")));
  eval_cmd->require_subcommand(1);
  add_eval_linkpred_thor(*eval_cmd);
  add_eval_search(*eval_cmd);
  add_eval_prior(*eval_cmd);
  add_eval_instructions(*eval_cmd);
  add_eval_goals(*eval_cmd);
  add_eval_memory_subcommand(*eval_cmd);
}

}  // namespace gnnav::cli
