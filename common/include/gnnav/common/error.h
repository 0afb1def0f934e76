#pragma once
// One exception type for every user-facing failure. The message is complete on its own: it
// names the file, the position (byte offset or line) and what was expected, because the CLI
// prints it as is and exits non-zero.
#include <stdexcept>
#include <string>

namespace gnnav {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace gnnav
