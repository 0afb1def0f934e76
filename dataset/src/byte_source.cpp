#include "gnnav/dataset/byte_source.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zip.h>
#include <zlib.h>

#include <cerrno>
#include <cstring>

#include "gnnav/common/error.h"

namespace gnnav::dataset {

namespace {

class FileSource : public ByteSource {
 public:
  FileSource(std::string path, int fd, uint64_t size) : path_(std::move(path)), fd_(fd), size_(size) {
    ::posix_fadvise(fd_, 0, 0, POSIX_FADV_SEQUENTIAL);
  }
  ~FileSource() override { ::close(fd_); }
  size_t read(char* out, size_t capacity) override {
    size_t got = 0;
    while (got < capacity) {
      ssize_t n = ::read(fd_, out + got, capacity - got);
      if (n < 0 && errno == EINTR) continue;
      if (n < 0) throw Error(path_ + ": read error at byte " + std::to_string(done_) + ": " + std::strerror(errno));
      if (n == 0) break;
      got += static_cast<size_t>(n);
      done_ += static_cast<uint64_t>(n);
    }
    return got;
  }
  uint64_t progress_done() const override { return done_; }
  uint64_t progress_total() const override { return size_; }
  const std::string& name() const override { return path_; }

 private:
  std::string path_;
  int fd_;
  uint64_t size_, done_ = 0;
};

class GzipSource : public ByteSource {
 public:
  GzipSource(std::string path, int fd, uint64_t size) : path_(std::move(path)), size_(size) {
    gz_ = gzdopen(fd, "rb");
    if (gz_ == nullptr) {
      ::close(fd);
      throw Error(path_ + ": cannot open as gzip");
    }
    gzbuffer(gz_, 1 << 20);
  }
  ~GzipSource() override { gzclose(gz_); }
  size_t read(char* out, size_t capacity) override {
    size_t got = 0;
    while (got < capacity) {
      unsigned chunk = static_cast<unsigned>(std::min<size_t>(capacity - got, 1u << 30));
      int n = gzread(gz_, out + got, chunk);
      if (n < 0) {
        int err = 0;
        const char* msg = gzerror(gz_, &err);
        throw Error(path_ + ": corrupt gzip data near compressed byte " + std::to_string(gzoffset(gz_)) +
                    " (decompressed byte " + std::to_string(decompressed_ + got) + "): " + msg);
      }
      if (n == 0) {
        int err = 0;
        gzerror(gz_, &err);
        if (err != Z_OK && err != Z_STREAM_END)
          throw Error(path_ + ": gzip stream ends early near compressed byte " + std::to_string(gzoffset(gz_)));
        break;
      }
      got += static_cast<size_t>(n);
    }
    decompressed_ += got;
    return got;
  }
  uint64_t progress_done() const override { return static_cast<uint64_t>(gzoffset(gz_)); }
  uint64_t progress_total() const override { return size_; }
  std::string offset_note() const override { return " of the decompressed JSON"; }
  const std::string& name() const override { return path_; }

 private:
  std::string path_;
  gzFile gz_ = nullptr;
  uint64_t size_, decompressed_ = 0;
};

class ZipSource : public ByteSource {
 public:
  explicit ZipSource(std::string path) : path_(std::move(path)) {
    int err = 0;
    archive_ = zip_open(path_.c_str(), ZIP_RDONLY | ZIP_CHECKCONS, &err);
    if (archive_ == nullptr) {
      zip_error_t ze;
      zip_error_init_with_code(&ze, err);
      std::string msg = zip_error_strerror(&ze);
      zip_error_fini(&ze);
      throw Error(path_ + ": not a readable zip archive: " + msg);
    }
    // The official download holds one entry, relationships.json; take the .json entry, and
    // refuse to guess when there are several.
    zip_int64_t n = zip_get_num_entries(archive_, 0);
    zip_int64_t chosen = -1;
    int json_entries = 0;
    for (zip_int64_t i = 0; i < n; ++i) {
      const char* nm = zip_get_name(archive_, static_cast<zip_uint64_t>(i), 0);
      if (nm == nullptr) continue;
      std::string s(nm);
      if (s.size() >= 5 && s.compare(s.size() - 5, 5, ".json") == 0 && s.find("__MACOSX") == std::string::npos) {
        ++json_entries;
        if (chosen < 0 || s.find("relationships") != std::string::npos) chosen = i;
      }
    }
    if (chosen < 0) {
      zip_close(archive_);
      throw Error(path_ + ": the zip archive holds no .json entry (expected relationships.json)");
    }
    entry_ = zip_get_name(archive_, static_cast<zip_uint64_t>(chosen), 0);
    (void)json_entries;
    zip_stat_t st;
    zip_stat_init(&st);
    if (zip_stat_index(archive_, static_cast<zip_uint64_t>(chosen), 0, &st) == 0 && (st.valid & ZIP_STAT_SIZE))
      total_ = st.size;
    file_ = zip_fopen_index(archive_, static_cast<zip_uint64_t>(chosen), 0);
    if (file_ == nullptr) {
      std::string msg = zip_strerror(archive_);
      zip_close(archive_);
      throw Error(path_ + ": cannot open entry " + entry_ + ": " + msg);
    }
  }
  ~ZipSource() override {
    if (file_ != nullptr) zip_fclose(file_);
    zip_discard(archive_);
  }
  size_t read(char* out, size_t capacity) override {
    size_t got = 0;
    while (got < capacity) {
      zip_int64_t n = zip_fread(file_, out + got, capacity - got);
      if (n < 0)
        throw Error(path_ + ": corrupt zip entry " + entry_ + " near decompressed byte " + std::to_string(done_ + got) +
                    ": " + zip_file_strerror(file_));
      if (n == 0) break;
      got += static_cast<size_t>(n);
    }
    done_ += got;
    return got;
  }
  uint64_t progress_done() const override { return done_; }
  uint64_t progress_total() const override { return total_; }
  std::string offset_note() const override { return " of " + entry_ + " in the zip"; }
  const std::string& name() const override { return path_; }

 private:
  std::string path_, entry_;
  zip_t* archive_ = nullptr;
  zip_file_t* file_ = nullptr;
  uint64_t total_ = 0, done_ = 0;
};

class MemorySource : public ByteSource {
 public:
  MemorySource(const char* data, size_t size, std::string name) : data_(data), size_(size), name_(std::move(name)) {}
  size_t read(char* out, size_t capacity) override {
    size_t n = std::min(capacity, size_ - done_);
    std::memcpy(out, data_ + done_, n);
    done_ += n;
    return n;
  }
  uint64_t progress_done() const override { return done_; }
  uint64_t progress_total() const override { return size_; }
  const std::string& name() const override { return name_; }

 private:
  const char* data_;
  size_t size_, done_ = 0;
  std::string name_;
};

}  // namespace

std::unique_ptr<ByteSource> open_byte_source(const std::string& path) {
  int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw Error(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0 || !S_ISREG(st.st_mode)) {
    ::close(fd);
    throw Error(path + ": not a regular file");
  }
  unsigned char magic[4] = {0, 0, 0, 0};
  ssize_t n = ::pread(fd, magic, sizeof magic, 0);
  uint64_t size = static_cast<uint64_t>(st.st_size);
  if (n >= 2 && magic[0] == 0x1f && magic[1] == 0x8b) return std::make_unique<GzipSource>(path, fd, size);
  if (n >= 4 && magic[0] == 'P' && magic[1] == 'K' && (magic[2] == 3 || magic[2] == 5)) {
    ::close(fd);
    return std::make_unique<ZipSource>(path);
  }
  return std::make_unique<FileSource>(path, fd, size);
}

std::unique_ptr<ByteSource> memory_byte_source(const char* data, size_t size, std::string name) {
  return std::make_unique<MemorySource>(data, size, std::move(name));
}

}  // namespace gnnav::dataset
