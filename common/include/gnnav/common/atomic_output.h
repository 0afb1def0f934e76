#pragma once
// Crash-safe output. A reader of our artefacts must see either the old file or the complete new
// one, never a prefix: every file is written to a temporary sibling, flushed, and renamed over
// the target (rename is atomic within a file system).
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

namespace gnnav {

// Writes `bytes` to `path` atomically (temporary file, fsync, rename). Throws gnnav::Error.
void write_file_atomically(const std::filesystem::path& path, std::string_view bytes);

// Reads a whole file; throws gnnav::Error naming the file when it cannot.
std::string read_whole_file(const std::filesystem::path& path);

// Collects the files of one output directory in memory and publishes them together at commit().
// When the directory does not exist yet, it is created under a temporary name and renamed into
// place, so a failed or killed run leaves no directory at all. When it exists, each file is
// replaced atomically. Nothing is written before commit(); destroying an uncommitted OutputDir
// leaves the file system untouched.
class OutputDir {
 public:
  explicit OutputDir(std::filesystem::path dir);
  void add(const std::string& name, std::string bytes);
  void commit();
  const std::filesystem::path& path() const { return dir_; }

 private:
  std::filesystem::path dir_;
  std::vector<std::pair<std::string, std::string>> files_;
};

}  // namespace gnnav
