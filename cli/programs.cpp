// The main() of each gnnav program (command_table.h): CMake defines GNNAV_COMMANDS as the list
// of the program's add_*_command functions.
#include "commands.h"

int main(int argc, char** argv) {
  using namespace gnnav::cli;
  return run_command_line(argc, argv, {GNNAV_COMMANDS});
}
