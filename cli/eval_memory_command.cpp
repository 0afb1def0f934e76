// `gnnav eval memory`: days in one home, the same searches with and without the home's memory
// (eval/memory_benchmark.h).
#include <cstdio>
#include <filesystem>
#include <memory>
#include <string>

#include "commands.h"
#include "gnnav/common/atomic_output.h"
#include "gnnav/eval/memory_benchmark.h"
#include "searcher_options.h"

namespace gnnav::cli {
namespace {

struct MemoryEvalArgs {
  std::string model, data, report, markdown, png;
  eval::MemoryBenchmarkOptions options;
  bool quiet = false;
};

void run_memory_eval(MemoryEvalArgs a) {
  const runtime::RuntimeModel model = runtime::RuntimeModel::load(a.model);
  a.options.progress = !a.quiet;
  const auto report = eval::run_memory_benchmark(model, a.data, a.options);
  const std::string md = eval::memory_benchmark_markdown(report);
  if (!a.report.empty()) {
    write_file_atomically(a.report, eval::memory_benchmark_json(report));
    write_file_atomically(
        !a.markdown.empty() ? a.markdown : std::filesystem::path(a.report).replace_extension(".md").string(), md);
    eval::write_memory_chart(
        !a.png.empty() ? a.png : std::filesystem::path(a.report).replace_extension(".png").string(), report);
  } else {
    if (!a.markdown.empty()) write_file_atomically(a.markdown, md);
    if (!a.png.empty()) eval::write_memory_chart(a.png, report);
  }
  if (!a.quiet) std::printf("%s", md.c_str());
}

}  // namespace

void add_eval_memory_subcommand(CLI::App& eval_cmd) {
  auto a = std::make_shared<MemoryEvalArgs>();
  auto& o = a->options;
  auto* c = eval_cmd.add_subcommand(
      "memory",
      "Days in one home: the same searches with and without the home's memory of earlier days (SR, SPL per day)");
  c->add_option("--model", a->model, "The model (.safetensors) of the gnn agent")->required()->check(CLI::ExistingFile);
  c->add_option("--data", a->data, "The AI2-THOR data directory (../shared/data/thor)")
      ->required()
      ->check(CLI::ExistingDirectory);
  c->add_option("--floorplans", o.floorplans,
                "Floorplans LO-HI of each room type: 21-30 is the test set, 1-20 is for tuning")
      ->capture_default_str();
  c->add_option("--homes", o.homes,
                "Whole homes instead (LO-HI of 1-30; 21-30 test, 1-20 tune): each day every room has that day's "
                "layout; --max-steps is 300, --prior-weight 0.5 and the rooms weighed unless given")
      ->excludes("--floorplans");
  c->add_option("--days", o.days, "Layouts (days) per home; day 0 is the floorplan as AI2-THOR has it")
      ->capture_default_str();
  c->add_option("--starts", o.starts, "Start poses per (floorplan, target), the same every day")->capture_default_str();
  c->add_flag("--all-targets", o.all_targets, "Every pickupable type as a target, not COS-POMDP's three per room type");
  c->add_option("--confirm", o.confirmations,
                "Confirmation guard on both methods: Done only after this many sightings in reach (0: none)")
      ->capture_default_str();
  c->add_flag("--ideal", o.ideal_detection, "Ideal detection: everything in view within range, no false positives");
  c->add_flag("--oracle-memory", o.oracle_memory,
              "A bound, not a method: the memory after each day is that day's true layout (every object where it "
              "was), not what the robot saw");
  c->add_option("--seed", o.seed, "Seed of the start poses and the detector noise")->capture_default_str();
  c->add_option("--layout-seed", o.layout.seed, "Seed of the layout generator")->capture_default_str();
  c->add_option("--move-probability", o.layout.move_probability,
                "Chance that an object is moved to another receptacle from one day to the next")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  c->add_option("--layouts", o.layouts,
                "Read the layouts from DIR/FloorPlanN_epK.json (scene format) instead of generating them")
      ->check(CLI::ExistingDirectory);
  c->add_option("--write-layouts", o.write_layouts,
                "Write the generated layouts to this directory, in the scene format");
  c->add_option("--prior-strength", o.memory.prior_strength, "Memory: the prior's pseudo-counts per type (Dirichlet)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--half-life", o.memory.half_life_days, "Memory: days after which a record weighs half")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--miss-weight", o.memory.miss_weight, "Memory: what a look that did not see a type counts (0 to 1)")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  c->add_option("--sightings", o.searcher.memory_sightings,
                "Memory: a find is remembered once seen at one spot in this many observations (1: every detection)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--vectors", o.vectors, "Word-vector cache: map types the model lacks to the nearest category by GloVe")
      ->check(CLI::ExistingFile);
  add_searcher_options(*c, o.searcher);
  add_room_options(*c, o.room_vectors, o.rooms);
  c->add_option("--threads", o.threads, "Worker threads (0: one per core)")->capture_default_str();
  c->add_option("--bootstrap", o.bootstrap, "Resamples of the paired intervals (memory minus no memory)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  c->add_option("--report", a->report,
                "Write the report as JSON here (the Markdown and the PNG chart beside it, .md and .png)");
  c->add_option("--markdown", a->markdown, "Write the Markdown tables here");
  c->add_option("--png", a->png, "Write the chart of SPL by day here");
  c->add_flag("-q,--quiet", a->quiet, "No progress and no table on the terminal");
  c->callback([a, c] {
    if (!a->options.homes.empty()) apply_home_defaults(*c, a->options.searcher, a->options.room_vectors);
    run_memory_eval(*a);
  });
}

}  // namespace gnnav::cli
