#include "gnnav/runtime/home_memory_file.h"

#include <cstring>
#include <unordered_map>
#include <vector>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"

namespace gnnav::runtime {
namespace {

constexpr uint8_t kHasPosition = 2;
constexpr char kMagic[8] = {'G', 'N', 'N', 'A', 'V', 'M', 'E', 'M'};

template <typename T>
void put(std::string& out, T v) {
  char b[sizeof(T)];
  std::memcpy(b, &v, sizeof(T));  // little-endian hosts only (x86-64, aarch64)
  out.append(b, sizeof(T));
}

void put_string(std::string& out, const std::string& s) {
  if (s.size() > 0xffff) throw Error("home memory: a name longer than 65535 bytes cannot be saved");
  put<uint16_t>(out, static_cast<uint16_t>(s.size()));
  out += s;
}

// An index over the distinct strings, in first-use order.
struct StringTable {
  std::vector<std::string> items;
  std::unordered_map<std::string, uint32_t> index;
  uint32_t of(const std::string& s) {
    const auto [it, added] = index.emplace(s, static_cast<uint32_t>(items.size()));
    if (added) items.push_back(s);
    return it->second;
  }
};

// Reads the file's fields in order; every error names the file and the offset.
class Reader {
 public:
  Reader(std::string_view bytes, const std::string& name) : bytes_(bytes), name_(name) {}
  template <typename T>
  T get(const char* what) {
    need(sizeof(T), what);
    T v;
    std::memcpy(&v, bytes_.data() + at_, sizeof(T));
    at_ += sizeof(T);
    return v;
  }
  std::string string(const char* what) {
    const uint16_t n = get<uint16_t>(what);
    need(n, what);
    std::string s(bytes_.substr(at_, n));
    at_ += n;
    return s;
  }
  [[noreturn]] void fail(const std::string& what) const { fail_at(at_, what); }
  [[noreturn]] void fail_at(size_t at, const std::string& what) const {
    throw Error(name_ + ": byte " + std::to_string(at) + ": " + what);
  }
  size_t at() const { return at_; }

 private:
  void need(size_t n, const char* what) const {
    if (bytes_.size() - at_ < n) fail(std::string("the file ends early: expected ") + what);
  }
  std::string_view bytes_;
  const std::string& name_;
  size_t at_ = 0;
};

std::vector<std::string> read_strings(Reader& r, const char* what) {
  const uint32_t n = r.get<uint32_t>(what);
  std::vector<std::string> out;
  for (uint32_t i = 0; i < n; ++i) out.push_back(r.string(what));
  return out;
}

}  // namespace

std::string serialize_home_memory(const HomeMemory& memory) {
  StringTable labels, places;
  for (const auto& r : memory.records()) labels.of(r.label), places.of(r.place);
  std::string out(kMagic, sizeof kMagic);
  put<uint32_t>(out, kHomeMemoryVersion);
  put<uint64_t>(out, memory.fingerprint());
  for (const StringTable* t : {&labels, &places}) {
    put<uint32_t>(out, static_cast<uint32_t>(t->items.size()));
    for (const auto& s : t->items) put_string(out, s);
  }
  put<uint32_t>(out, static_cast<uint32_t>(memory.size()));
  for (const auto& r : memory.records()) {
    put<uint32_t>(out, labels.index.at(r.label));
    put<uint32_t>(out, places.index.at(r.place));
    put<double>(out, r.day);
    put<uint8_t>(out, static_cast<uint8_t>(static_cast<uint8_t>(r.kind) | (r.position ? kHasPosition : 0)));
    if (r.position)
      for (int i = 0; i < 3; ++i) put<float>(out, (*r.position)[i]);
  }
  put<uint64_t>(out, fnv1a64(out));
  return out;
}

HomeMemory parse_home_memory(std::string_view bytes, const std::string& name, std::optional<uint64_t> expected_home,
                             HomeMemoryOptions options) {
  Reader r(bytes, name);
  if (bytes.size() < sizeof kMagic || std::memcmp(bytes.data(), kMagic, sizeof kMagic) != 0)
    r.fail("not a gnnav home memory (expected the magic \"GNNAVMEM\")");
  if (bytes.size() < sizeof kMagic + 8) r.fail("the file ends early: expected the version and the checksum");
  const uint64_t stored = [&] {
    uint64_t v;
    std::memcpy(&v, bytes.data() + bytes.size() - 8, 8);
    return v;
  }();
  if (stored != fnv1a64(bytes.substr(0, bytes.size() - 8)))
    r.fail_at(bytes.size() - 8, "the checksum does not match: the file is corrupt or was cut short");
  for (size_t i = 0; i < sizeof kMagic; ++i) r.get<char>("the magic");
  const uint32_t version = r.get<uint32_t>("the version");
  if (version != kHomeMemoryVersion)
    r.fail_at(8, "format version " + std::to_string(version) + ", expected " + std::to_string(kHomeMemoryVersion));
  const uint64_t home = r.get<uint64_t>("the home fingerprint");
  if (expected_home && home != *expected_home)
    r.fail_at(12, "this memory was made in another home (fingerprint " + hex64(home) + ", this home's is " +
                      hex64(*expected_home) + ")");
  const auto labels = read_strings(r, "a type name");
  const auto places = read_strings(r, "a place name");
  HomeMemory memory(home, options);
  const uint32_t n = r.get<uint32_t>("the record count");
  for (uint32_t i = 0; i < n; ++i) {
    const size_t at = r.at();
    const uint32_t l = r.get<uint32_t>("a record"), p = r.get<uint32_t>("a record");
    const double day = r.get<double>("a record");
    const uint8_t flags = r.get<uint8_t>("a record");
    if (l >= labels.size() || p >= places.size() || (flags & ~(kHasPosition | 1u)) != 0)
      r.fail_at(at, "record " + std::to_string(i) + " names no type, place or kind");
    std::optional<Eigen::Vector3f> position;
    if (flags & kHasPosition) {
      position.emplace();
      for (int k = 0; k < 3; ++k) (*position)[k] = r.get<float>("a record's position");
    }
    memory.add({labels[l], places[p], day, static_cast<MemoryKind>(flags & 1u), position});
  }
  if (r.at() != bytes.size() - 8) r.fail("expected the checksum after the last record");
  return memory;
}

void save_home_memory(const HomeMemory& memory, const std::filesystem::path& path) {
  write_file_atomically(path, serialize_home_memory(memory));
}

HomeMemory load_home_memory(const std::filesystem::path& path, std::optional<uint64_t> expected_home,
                            HomeMemoryOptions options) {
  return parse_home_memory(read_whole_file(path), path.string(), expected_home, options);
}

}  // namespace gnnav::runtime
