#pragma once
// The batch job `gnnav pipeline --config FILE` runs (docs/pipeline.md): where the graph comes
// from, the trainer's options, a sweep over some of them, and what to evaluate with the best
// run. Read from YAML with yaml-cpp; every error names the file, the line and the column, and
// what was expected. Relative paths are resolved against the config file's directory.
#include <filesystem>
#include <map>
#include <string>
#include <vector>

namespace gnnav::pipeline {

struct PipelineConfig {
  std::string name = "pipeline";  // shown in the summary and the comparison table
  std::filesystem::path out;      // the job's directory (default: out/<name> in the working directory)

  // The graph: the embedded household sample (default), VG relationships files, or count tables.
  enum class GraphSource { kSample, kVg, kCounts };
  GraphSource graph_source = GraphSource::kSample;
  std::vector<std::filesystem::path> graph_files;
  std::filesystem::path object_aliases, predicate_aliases;
  std::filesystem::path graph_synsets;               // --synsets: VG's object_synsets.json
  std::filesystem::path extra_categories;            // --extra-categories: the robot's labels
  std::map<std::string, std::string> graph_options;  // further `gnnav graph` options (--key value)

  std::filesystem::path embeddings;  // the GloVe cache; empty: the build's wink-glove-100d.gnnv

  // `gnnav train` options by their long names (without --), the same for every run...
  std::map<std::string, std::string> train;
  // ... and the swept ones: every combination of their values is one run, in the order the keys
  // appear (the last key varies fastest).
  std::vector<std::pair<std::string, std::vector<std::string>>> sweep;

  // Zero-shot link prediction on the AI2-THOR floorplans (a thor data directory), per run.
  std::filesystem::path thor;

  // One search and one plan with the best run's model (by validation AUC, never by test).
  struct Search {
    std::filesystem::path scene, reachable;  // an AI2-THOR scene and its reachable positions
    std::string target;
    bool enabled() const { return !scene.empty(); }
  } search;
  // And one search in a whole home (sim/home_world.h): home N of the thor data directory.
  struct HomeSearch {
    int home = 0;                // 1-30 (1-20 tune, 21-30 test)
    std::filesystem::path data;  // the thor data directory (scenes/, reachable/)
    std::string target;
    bool enabled() const { return home > 0; }
  } home_search;
  struct Plan {
    std::filesystem::path scene;  // its reachable positions are at ../reachable/<same name>
    std::string instruction;
    // The goal parser; empty: train one in the job directory from `templates` (sgl_templates.json),
    // or, without them, from the built-in cut templates alone.
    std::filesystem::path goal_parser, templates;
    // When a search in the simulated plan fails, open the closed containers the model ranks
    // likeliest (gnnav plan --open-containers; beyond the paper).
    bool open_containers = false;
    bool enabled() const { return !scene.empty(); }
  } plan;
};

// One run of the sweep: its name ("seed=1,lr=0.01"; "default" without a sweep) and the train
// options it adds to the shared ones.
struct PipelineRun {
  std::string name;
  std::map<std::string, std::string> options;
};

// Parses a config from text; `file` names it in errors and anchors relative paths.
PipelineConfig parse_pipeline_config(const std::string& text, const std::filesystem::path& file);
PipelineConfig load_pipeline_config(const std::filesystem::path& file);

// The runs of the sweep, in order. Throws gnnav::Error when the product exceeds max_runs.
std::vector<PipelineRun> expand_sweep(const PipelineConfig& config, size_t max_runs = 1000);

// The `gnnav train` options a config may set (validated while parsing, so a typo is reported
// with its line, not by a child process halfway through the job).
const std::vector<std::string>& pipeline_train_options();

}  // namespace gnnav::pipeline
