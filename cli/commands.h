#pragma once
// Each job of the `gnnav` program registers its subcommand here; the callbacks throw
// gnnav::Error for anything the user must fix, and main() turns that into a message and exit 1.
#include <CLI/CLI.hpp>

#include <string>

namespace gnnav::cli {

// A model `scripts/build.sh` leaves in the build directory (beside cli/, where the gnnav binary
// is): "goal-parser.safetensors", "link-thor101.safetensors". Throws gnnav::Error naming the
// path and how to make the file when it is not there.
std::string build_model(const std::string& file, const std::string& how);

void add_graph_command(CLI::App& app);
void add_train_command(CLI::App& app);
void add_model_command(CLI::App& app);
void add_serve_command(CLI::App& app);
void add_search_command(CLI::App& app);
void add_eval_command(CLI::App& app);
void add_goal_command(CLI::App& app);
void add_plan_command(CLI::App& app);
void add_pipeline_command(CLI::App& app);

}  // namespace gnnav::cli
