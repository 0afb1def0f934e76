#include <cstdio>
#include <exception>

#include "commands.h"
#include "gnnav/common/error.h"

#include <unistd.h>

#include <climits>
#include <filesystem>

namespace gnnav::cli {

std::string build_model(const std::string& file, const std::string& how) {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  const std::filesystem::path dir = n > 0 ? std::filesystem::path(std::string(buf, static_cast<size_t>(n))).parent_path().parent_path()
                                          : std::filesystem::path(".");
  const std::filesystem::path p = dir / file;
  if (!std::filesystem::exists(p)) throw Error(p.string() + ": no default model there (" + how + ")");
  return p.string();
}

}  // namespace gnnav::cli

int main(int argc, char** argv) {
  CLI::App app{"gnnav: zero-shot object search with a large-scale object relationship prior (GNN-Nav)"};
  app.require_subcommand(1);
  app.set_version_flag("--version", "gnnav 0.1.0");
  gnnav::cli::add_graph_command(app);
  gnnav::cli::add_train_command(app);
  gnnav::cli::add_model_command(app);
  gnnav::cli::add_serve_command(app);
  gnnav::cli::add_search_command(app);
  gnnav::cli::add_eval_command(app);
  gnnav::cli::add_goal_command(app);
  gnnav::cli::add_plan_command(app);
  gnnav::cli::add_pipeline_command(app);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  } catch (const gnnav::Error& e) {
    std::fprintf(stderr, "gnnav: error: %s\n", e.what());
    return 1;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "gnnav: error: out of memory\n");
    return 1;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "gnnav: internal error: %s\n", e.what());
    return 2;
  }
  return 0;
}
