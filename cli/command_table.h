#pragma once
// The commands of `gnnav` and the program that runs each. `gnnav` itself (main.cpp) is a small
// dispatcher that loads no heavy library: it prints the list below for --help and replaces
// itself (execv) with the program for the command, so a command loads only what it needs:
//   gnnav-data      graph                         the dataset stage (simdjson, ICU, WordNet, libzip)
//   gnnav-learn     train, embeddings, model,     the trainer (Ceres, SuiteSparse, OpenCV for curves)
//                   goal train
//   gnnav-robot     serve, memory, prior          the runtime and its searcher: no simulator, no trainer
//   gnnav-sim       search, goal, plan            the simulator's commands (sim/, the AI2-THOR world)
//   gnnav-eval      eval                          the benchmarks (eval/, with scoring/; no trainer)
//   gnnav-pipeline  pipeline                      runs the others as child processes (yaml-cpp)
// The programs sit beside `gnnav` in the build tree, and in LIBEXECDIR/gnnav when installed.
#include <string_view>

namespace gnnav::cli {

struct CommandRoute {
  std::string_view command;
  std::string_view subcommand;  // empty: any
  std::string_view program;
  std::string_view summary;
};

// The first route whose command (and subcommand, if it names one) matches wins.
inline constexpr CommandRoute kCommandRoutes[] = {
    {"graph", "", "gnnav-data",
     "Build the object co-occurrence graph from Visual Genome relationships or count tables"},
    {"train", "", "gnnav-learn", "Train the GAT encoder and link predictor on a co-occurrence graph"},
    {"embeddings", "", "gnnav-learn", "Word vectors for node features"},
    {"model", "", "gnnav-learn", "Inspect a model file, or export it in PyTorch's layout"},
    {"goal", "train", "gnnav-learn", "Train the goal parser"},
    {"goal", "", "gnnav-sim",
     "Instructions to goals (action, object, subject), e.g. \"cut bread knife\"; `goal train` trains the parser"},
    {"plan", "", "gnnav-sim",
     "An instruction to a goal and an optimal plan in an AI2-THOR floorplan, with search steps for unseen objects"},
    {"search", "", "gnnav-sim",
     "Search for an object in an AI2-THOR floorplan with the searcher the robot runs (ideal or noisy detection)"},
    {"serve", "", "gnnav-robot", "The runtime as a JSON-lines service on stdin/stdout (for robots in any language)"},
    {"memory", "", "gnnav-robot",
     "A home's memory of where things were found: `memory inspect FILE` shows each type's likeliest places"},
    {"prior", "", "gnnav-robot",
     "Rank receptacles for a target with the learned prior alone: shares, and what each leaned on"},
    {"eval", "", "gnnav-eval", "Evaluations on real AI2-THOR data"},
    {"pipeline", "", "gnnav-pipeline", "The whole job: graph, training, export, evaluation, a search and a plan"},
};

inline std::string_view summary_of(std::string_view command, std::string_view subcommand = "") {
  for (const auto& r : kCommandRoutes)
    if (r.command == command && r.subcommand == subcommand) return r.summary;
  return "";
}

}  // namespace gnnav::cli
