#include <unistd.h>

#include <climits>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>

#include "commands.h"
#include "gnnav/common/error.h"
#include "gnnav/common/version.h"
#include "self_executable.h"

namespace gnnav::cli {
namespace fs = std::filesystem;

fs::path self_executable() {
  const std::string path = self_executable_path();
  if (path.empty()) throw Error("cannot find this program's own file (/proc/self/exe)");
  return path;
}

fs::path gnnav_executable() {
  if (const char* e = std::getenv("GNNAV_EXE"); e && *e) return e;
  return self_executable().parent_path() / "gnnav";
}

std::string build_model(const std::string& file, const std::string& how) {
  const fs::path p = self_executable().parent_path().parent_path() / file;
  if (!fs::exists(p)) throw Error(p.string() + ": no default model there (" + how + ")");
  return p.string();
}

std::string default_word_vectors() {
  if (const char* e = std::getenv("GNNAV_EMBEDDINGS"); e != nullptr && *e) return e;
  const fs::path p = self_executable().parent_path().parent_path() / kBuildWordVectors;
  return fs::exists(p) ? p.string() : "";
}

int run_command_line(int argc, char** argv, std::initializer_list<AddCommand> commands) {
  CLI::App app{"gnnav: zero-shot object search with a large-scale object relationship prior (GNN-Nav)", "gnnav"};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("gnnav ") + kVersion);
  for (AddCommand add : commands) add(app);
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

}  // namespace gnnav::cli
