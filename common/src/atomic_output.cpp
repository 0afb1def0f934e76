#include "gnnav/common/atomic_output.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <fstream>
#include <random>
#include <sstream>

#include "gnnav/common/error.h"

namespace gnnav {
namespace fs = std::filesystem;

namespace {

std::string unique_suffix() {
  std::random_device rd;
  std::ostringstream s;
  s << ".tmp-" << ::getpid() << "-" << std::hex << rd();
  return s.str();
}

void write_all_and_sync(const fs::path& path, std::string_view bytes) {
  int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(path.string() + ": cannot create: " + std::strerror(errno));
  const char* p = bytes.data();
  size_t left = bytes.size();
  while (left > 0) {
    ssize_t n = ::write(fd, p, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      int e = errno;
      ::close(fd);
      ::unlink(path.c_str());
      throw Error(path.string() + ": write failed: " + std::strerror(e));
    }
    p += n;
    left -= static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    int e = errno;
    ::unlink(path.c_str());
    throw Error(path.string() + ": cannot flush: " + std::strerror(e));
  }
}

void sync_directory(const fs::path& dir) {
  int fd = ::open(dir.empty() ? "." : dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd >= 0) {
    ::fsync(fd);
    ::close(fd);
  }
}

}  // namespace

void write_file_atomically(const fs::path& path, std::string_view bytes) {
  fs::path tmp = path;
  tmp += unique_suffix();
  write_all_and_sync(tmp, bytes);
  std::error_code ec;
  fs::rename(tmp, path, ec);
  if (ec) {
    fs::remove(tmp, ec);
    throw Error(path.string() + ": cannot move the finished file into place: " + ec.message());
  }
  sync_directory(path.parent_path());
}

std::string read_whole_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open for reading");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw Error(path.string() + ": read error");
  return std::move(s).str();
}

OutputDir::OutputDir(fs::path dir) : dir_(std::move(dir)) {}

void OutputDir::add(const std::string& name, std::string bytes) {
  files_.emplace_back(name, std::move(bytes));
}

void OutputDir::commit() {
  std::error_code ec;
  if (fs::is_directory(dir_, ec)) {
    for (const auto& [name, bytes] : files_) write_file_atomically(dir_ / name, bytes);
    return;
  }
  if (fs::exists(dir_, ec)) throw Error(dir_.string() + ": exists and is not a directory");
  fs::path parent = dir_.parent_path();
  if (!parent.empty() && !fs::is_directory(parent, ec)) {
    fs::create_directories(parent, ec);
    if (ec) throw Error(parent.string() + ": cannot create directory: " + ec.message());
  }
  fs::path staging = dir_;
  staging += unique_suffix();
  fs::create_directory(staging, ec);
  if (ec) throw Error(staging.string() + ": cannot create directory: " + ec.message());
  try {
    for (const auto& [name, bytes] : files_) write_all_and_sync(staging / name, bytes);
    sync_directory(staging);
    fs::rename(staging, dir_, ec);
    if (ec) throw Error(dir_.string() + ": cannot move the finished directory into place: " + ec.message());
    sync_directory(parent);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
}

}  // namespace gnnav
