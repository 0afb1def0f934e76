// `gnnav`, the dispatcher: it links no heavy library, so `gnnav --help` is instant. For a command
// it replaces itself (execv, the same process) with the program that runs it (command_table.h),
// found beside it in the build tree or in ../libexec/gnnav when installed. That program parses
// the command line, so `gnnav graph --help` is the graph program's help.
#include <unistd.h>

#include <cerrno>
#include <climits>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <string_view>

#include "command_table.h"
#include "gnnav/common/version.h"
#include "self_executable.h"

namespace {

void print_help(FILE* out) {
  std::fprintf(out,
               "gnnav: zero-shot object search with a large-scale object relationship prior (GNN-Nav)\n"
               "Usage: gnnav [--help] [--version] COMMAND [ARGS...]\n\n"
               "Commands:\n");
  std::string_view last;
  for (const auto& r : gnnav::cli::kCommandRoutes) {
    if (!r.subcommand.empty() || r.command == last) continue;
    last = r.command;
    std::fprintf(out, "  %-11.*s %.*s\n", static_cast<int>(r.command.size()), r.command.data(),
                 static_cast<int>(r.summary.size()), r.summary.data());
  }
  std::fprintf(out, "\n`gnnav COMMAND --help` lists a command's options.\n");
}

// The program for argv[1] (and argv[2] when a route names a subcommand), or empty.
std::string_view program_for(int argc, char** argv) {
  const std::string_view command = argv[1];
  for (const auto& r : gnnav::cli::kCommandRoutes)
    if (r.command == command && (r.subcommand.empty() || (argc > 2 && r.subcommand == argv[2]))) return r.program;
  return {};
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2 || !std::strcmp(argv[1], "--help") || !std::strcmp(argv[1], "-h")) {
    print_help(argc < 2 ? stderr : stdout);
    return argc < 2 ? 1 : 0;
  }
  if (!std::strcmp(argv[1], "--version")) {
    std::printf("gnnav %s\n", gnnav::kVersion);
    return 0;
  }
  const std::string_view program = program_for(argc, argv);
  if (program.empty()) {
    std::fprintf(stderr, "gnnav: error: unknown command \"%s\"\n\n", argv[1]);
    print_help(stderr);
    return 1;
  }
  const std::string self = gnnav::cli::self_executable_path();
  const std::string dir = self.substr(0, self.rfind('/') + 1);
  ::setenv("GNNAV_EXE", self.c_str(), 1);  // for commands that run other commands
  for (const std::string& candidate : {dir + std::string(program), dir + "../libexec/gnnav/" + std::string(program)}) {
    if (::access(candidate.c_str(), X_OK) != 0) continue;
    ::execv(candidate.c_str(), argv);
    std::fprintf(stderr, "gnnav: error: cannot run %s: %s\n", candidate.c_str(), std::strerror(errno));
    return 1;
  }
  std::fprintf(stderr, "gnnav: error: the program for \"%s\" (%.*s) is not installed beside %s\n", argv[1],
               static_cast<int>(program.size()), program.data(), self.c_str());
  return 1;
}
