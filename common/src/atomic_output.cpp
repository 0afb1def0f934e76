#include "gnnav/common/atomic_output.h"

#include <fcntl.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <cerrno>
#include <cstdlib>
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

// Fault injection for the crash-safety test (tests/cli/test_crash_safety.py); both variables are
// unset in normal use and then cost one getenv per process.
//   GNNAV_TEST_KILL_IN_WRITE=N  the process SIGKILLs itself halfway through writing the N-th file
//                               (counting from 1), as a power cut or the OOM killer would;
//   GNNAV_TEST_WRITE_LOG=FILE   every file that reached its final name is appended to FILE, so
//                               the test learns each command's artefacts from the command itself.
struct WriteFaults {
  long kill_at = 0;
  const char* log = nullptr;
  std::atomic<long> writes{0};
  WriteFaults() {
    if (const char* k = std::getenv("GNNAV_TEST_KILL_IN_WRITE")) kill_at = std::atol(k);
    log = std::getenv("GNNAV_TEST_WRITE_LOG");
  }
};

WriteFaults& write_faults() {
  static WriteFaults faults;
  return faults;
}

void log_finished_write(const fs::path& path) {
  const char* log = write_faults().log;
  if (log == nullptr) return;
  const std::string line = path.string() + "\n";
  int fd = ::open(log, O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644);
  if (fd < 0) return;
  [[maybe_unused]] ssize_t n = ::write(fd, line.data(), line.size());  // O_APPEND: one line, whole
  ::close(fd);
}

void write_all_and_sync(const fs::path& path, std::string_view bytes) {
  int fd = ::open(path.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) throw Error(path.string() + ": cannot create: " + std::strerror(errno));
  const char* p = bytes.data();
  size_t left = bytes.size();
  WriteFaults& faults = write_faults();
  if (faults.kill_at > 0 && ++faults.writes == faults.kill_at) {
    [[maybe_unused]] ssize_t n = ::write(fd, p, left / 2);
    ::raise(SIGKILL);
  }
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

// A killed writer leaves its temporary sibling (NAME.tmp-PID-XXXX) behind; no reader opens it,
// but it would pile up. The next writer of NAME removes those whose process is gone.
void remove_stale_temporaries(const fs::path& path) {
  const std::string prefix = path.filename().string() + ".tmp-";
  std::error_code ec;
  const fs::path dir = path.parent_path().empty() ? fs::path(".") : path.parent_path();
  for (fs::directory_iterator it(dir, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (name.compare(0, prefix.size(), prefix) != 0) continue;
    const long pid = std::strtol(name.c_str() + prefix.size(), nullptr, 10);
    if (pid > 0 && ::kill(static_cast<pid_t>(pid), 0) == -1 && errno == ESRCH) {
      std::error_code ignored;
      fs::remove_all(it->path(), ignored);
    }
  }
}

}  // namespace

void write_file_atomically(const fs::path& path, std::string_view bytes) {
  remove_stale_temporaries(path);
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
  log_finished_write(path);
}

std::string read_whole_file(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path.string() + ": cannot open for reading");
  std::ostringstream s;
  s << in.rdbuf();
  if (in.bad()) throw Error(path.string() + ": read error");
  return std::move(s).str();
}

OutputDir::OutputDir(fs::path dir) : dir_(dir.lexically_normal()) {
  // "graph/" names the directory graph: without this its parent would be graph itself.
  while (!dir_.empty() && dir_.filename().empty() && dir_ != dir_.root_path()) dir_ = dir_.parent_path();
}

void OutputDir::add(const std::string& name, std::string bytes) { files_.emplace_back(name, std::move(bytes)); }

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
  remove_stale_temporaries(dir_);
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
    for (const auto& file : files_) log_finished_write(dir_ / file.first);
  } catch (...) {
    fs::remove_all(staging, ec);
    throw;
  }
}

}  // namespace gnnav
