#pragma once
// This program's own file, from /proc/self/exe: the dispatcher finds its programs beside it, and
// the programs find the dispatcher. Header-only, so the dispatcher links no library.
#include <unistd.h>
#include <climits>
#include <string>

namespace gnnav::cli {

// The path, or "" when /proc is not there.
inline std::string self_executable_path() {
  char buf[PATH_MAX];
  const ssize_t n = ::readlink("/proc/self/exe", buf, sizeof buf - 1);
  return n > 0 ? std::string(buf, static_cast<size_t>(n)) : std::string();
}

}  // namespace gnnav::cli
