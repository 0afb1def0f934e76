#pragma once
// A read-only memory map of a whole file (RAII). The runtime reads model files through it, so
// loading costs page-ins of what is used, not a copy of the file.
#include <cstddef>
#include <filesystem>
#include <string_view>

namespace gnnav::runtime {

class MappedFile {
 public:
  // Throws gnnav::Error naming the file when it cannot be opened or mapped.
  explicit MappedFile(const std::filesystem::path& path);
  ~MappedFile();
  MappedFile(const MappedFile&) = delete;
  MappedFile& operator=(const MappedFile&) = delete;
  MappedFile(MappedFile&& o) noexcept;
  MappedFile& operator=(MappedFile&& o) noexcept;

  std::string_view bytes() const { return {static_cast<const char*>(data_), size_}; }

 private:
  void* data_ = nullptr;
  size_t size_ = 0;
};

}  // namespace gnnav::runtime
