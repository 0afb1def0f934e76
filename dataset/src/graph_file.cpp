#include "gnnav/dataset/graph_file.h"

#include <zlib.h>

#include <algorithm>
#include <bit>
#include <cstring>
#include <map>
#include <optional>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"

namespace gnnav::dataset {

static_assert(std::endian::native == std::endian::little, "the graph file is little-endian");

namespace {

constexpr char kMagic[8] = {'G', 'N', 'N', 'A', 'V', 'G', 'R', 'F'};
constexpr size_t kHeaderSize = 64;
constexpr size_t kEntrySize = 24;

uint32_t crc32_of(std::string_view bytes) {
  uLong c = crc32(0L, Z_NULL, 0);
  const auto* p = reinterpret_cast<const Bytef*>(bytes.data());
  size_t left = bytes.size();
  while (left > 0) {
    uInt chunk = static_cast<uInt>(std::min<size_t>(left, 1u << 30));
    c = crc32(c, p, chunk);
    p += chunk;
    left -= chunk;
  }
  return static_cast<uint32_t>(c);
}

class Writer {
 public:
  void section(const char (&tag)[9], std::string bytes) {
    sections_.emplace_back(std::string(tag, 8), std::move(bytes));
  }
  template <class T>
  static std::string pod(const std::vector<T>& v) {
    return std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T));
  }
  static std::string strings(const std::vector<std::string>& v) {
    std::vector<uint64_t> offsets{0};
    std::string blob;
    for (const auto& s : v) {
      blob += s;
      offsets.push_back(blob.size());
    }
    uint64_t n = v.size();
    std::string out(reinterpret_cast<const char*>(&n), 8);
    out += pod(offsets);
    out += blob;
    return out;
  }
  std::string finish() const {
    std::string out(kHeaderSize + kEntrySize * sections_.size(), '\0');
    std::string table;
    for (const auto& [tag, bytes] : sections_) {
      while (out.size() % 8 != 0) out.push_back('\0');
      uint64_t offset = out.size(), size = bytes.size();
      table += tag;
      table.append(reinterpret_cast<const char*>(&offset), 8);
      table.append(reinterpret_cast<const char*>(&size), 8);
      out += bytes;
    }
    while (out.size() % 8 != 0) out.push_back('\0');
    std::memcpy(out.data() + kHeaderSize, table.data(), table.size());
    std::memcpy(out.data(), kMagic, 8);
    put32(out, 8, kGraphFormatVersion);
    put32(out, 12, static_cast<uint32_t>(sections_.size()));
    put64(out, 16, out.size());
    put32(out, 28, kHeaderSize);
    put32(out, 24, crc32_of(std::string_view(out).substr(kHeaderSize)));
    return out;
  }

 private:
  static void put32(std::string& s, size_t at, uint32_t v) { std::memcpy(s.data() + at, &v, 4); }
  static void put64(std::string& s, size_t at, uint64_t v) { std::memcpy(s.data() + at, &v, 8); }
  std::vector<std::pair<std::string, std::string>> sections_;
};

std::vector<uint32_t> flatten(const std::vector<std::array<uint32_t, 2>>& pairs) {
  std::vector<uint32_t> out;
  out.reserve(pairs.size() * 2);
  for (const auto& [a, b] : pairs) {
    out.push_back(a);
    out.push_back(b);
  }
  return out;
}

class Reader {
 public:
  Reader(std::string_view bytes, std::string name) : bytes_(bytes), name_(std::move(name)) {
    if (bytes_.size() < kHeaderSize) fail(bytes_.size(), "file too short for the 64-byte header (truncated?)");
    if (std::memcmp(bytes_.data(), kMagic, 8) != 0) fail(0, "not a gnnav graph file (magic \"GNNAVGRF\" expected)");
    const uint32_t version = get<uint32_t>(8);
    if (version != kGraphFormatVersion)
      fail(8, "format version " + std::to_string(version) + ", this gnnav reads version " +
                  std::to_string(kGraphFormatVersion));
    const uint64_t size = get<uint64_t>(16);
    if (size != bytes_.size())
      fail(16, "header says " + std::to_string(size) + " bytes, file has " + std::to_string(bytes_.size()) +
                   " (truncated or appended to?)");
    if (get<uint32_t>(28) != kHeaderSize) fail(28, "unexpected header size");
    const uint32_t crc = crc32_of(bytes_.substr(kHeaderSize));
    if (crc != get<uint32_t>(24)) fail(24, "checksum mismatch: the file is corrupted");
    const uint32_t count = get<uint32_t>(12);
    if (count > 4096 || kHeaderSize + static_cast<uint64_t>(count) * kEntrySize > bytes_.size())
      fail(12, "section table does not fit in the file");
    uint64_t prev_end = kHeaderSize + static_cast<uint64_t>(count) * kEntrySize;
    for (uint32_t i = 0; i < count; ++i) {
      const size_t at = kHeaderSize + i * kEntrySize;
      std::string tag(bytes_.substr(at, 8));
      const uint64_t off = get<uint64_t>(at + 8), len = get<uint64_t>(at + 16);
      if (off % 8 != 0 || off < prev_end || off > bytes_.size() || len > bytes_.size() - off)
        fail(at, "section " + tag + " lies outside the file or overlaps the one before");
      if (!sections_.emplace(tag, std::make_pair(off, len)).second) fail(at, "section " + tag + " appears twice");
      prev_end = off + len;
    }
  }

  bool has(const char* tag) const { return sections_.count(tag) != 0; }
  template <class T>
  std::vector<T> array(const char* tag, std::optional<uint64_t> expect_count = std::nullopt) const {
    auto [off, len] = find(tag);
    if (len % sizeof(T) != 0)
      fail(off, std::string("section ") + tag + " has a size that is not a whole number of elements");
    if (expect_count && len / sizeof(T) != *expect_count)
      fail(off, std::string("section ") + tag + " holds " + std::to_string(len / sizeof(T)) + " elements, expected " +
                    std::to_string(*expect_count));
    std::vector<T> v(len / sizeof(T));
    if (len > 0) std::memcpy(v.data(), bytes_.data() + off, len);
    return v;
  }

  std::vector<std::string> strings(const char* tag) const {
    auto [off, len] = find(tag);
    if (len < 8) fail(off, std::string("section ") + tag + " is too short");
    const uint64_t n = get<uint64_t>(off);
    if (n >= (len - 8) / 8) fail(off, std::string("section ") + tag + ": string count does not fit");
    std::vector<std::string> out;
    out.reserve(n);
    const uint64_t blob = off + 8 + (n + 1) * 8, blob_len = len - 8 - (n + 1) * 8;
    uint64_t prev = 0;
    for (uint64_t i = 0; i <= n; ++i) {
      const uint64_t o = get<uint64_t>(off + 8 + i * 8);
      if ((i == 0 && o != 0) || o < prev || o > blob_len)
        fail(off + 8 + i * 8, std::string("section ") + tag + ": bad string offset");
      if (i > 0) out.emplace_back(bytes_.substr(blob + prev, o - prev));
      prev = o;
    }
    if (prev != blob_len) fail(off, std::string("section ") + tag + ": trailing bytes after the strings");
    return out;
  }

  std::string text(const char* tag) const {
    auto [off, len] = find(tag);
    return std::string(bytes_.substr(off, len));
  }

  uint64_t offset_of(const char* tag) const { return find(tag).first; }

  [[noreturn]] void fail(uint64_t at, const std::string& what) const {
    throw Error(name_ + ": byte " + std::to_string(at) + ": " + what);
  }

 private:
  template <class T>
  T get(uint64_t at) const {
    T v;
    std::memcpy(&v, bytes_.data() + at, sizeof(T));
    return v;
  }
  std::pair<uint64_t, uint64_t> find(const char* tag) const {
    auto it = sections_.find(tag);
    if (it == sections_.end()) fail(64, std::string("missing section ") + tag);
    return it->second;
  }
  std::string_view bytes_;
  std::string name_;
  std::map<std::string, std::pair<uint64_t, uint64_t>> sections_;
};

std::vector<std::array<uint32_t, 2>> pairs_of(const std::vector<uint32_t>& flat) {
  std::vector<std::array<uint32_t, 2>> out(flat.size() / 2);
  for (size_t i = 0; i < out.size(); ++i) out[i] = {flat[2 * i], flat[2 * i + 1]};
  return out;
}

// The sections in file order, each checked against what came before.
void read_graph_nodes(const Reader& r, CooccurrenceGraph& g) {
  g.metadata_json = r.text("METAJSON");
  g.categories = r.strings("CATNAMES");
  const uint64_t n = g.categories.size();
  if (n >= 0xffffffffull) r.fail(r.offset_of("CATNAMES"), "too many categories");
  for (uint64_t i = 1; i < n; ++i)
    if (!(g.categories[i - 1] < g.categories[i]))
      r.fail(r.offset_of("CATNAMES"), "category names are not sorted and unique");
  g.category_frequency = r.array<uint64_t>("CATFREQS", n);
  g.predicates = r.strings("PREDNAME");
  g.predicate_spatial = r.array<uint8_t>("PREDSPAT", g.predicates.size());
}

void read_graph_edges(const Reader& r, CooccurrenceGraph& g) {
  const uint64_t n = g.categories.size();
  const auto flat = r.array<uint32_t>("EDGEPAIR");
  if (flat.size() % 2 != 0) r.fail(r.offset_of("EDGEPAIR"), "odd number of edge endpoints");
  g.edges = pairs_of(flat);
  for (uint64_t e = 0; e < g.edges.size(); ++e) {
    const auto [u, v] = g.edges[e];
    if (!(u < v && v < n))
      r.fail(r.offset_of("EDGEPAIR") + e * 8, "edge " + std::to_string(e) + " is not (u < v < categories)");
    if (e > 0 && !(g.edges[e - 1] < g.edges[e]))
      r.fail(r.offset_of("EDGEPAIR") + e * 8, "edges are not sorted and unique");
  }
}

// Each edge's counts per predicate, and (optional) the part of each count in the edge's direction.
void read_graph_edge_counts(const Reader& r, CooccurrenceGraph& g) {
  g.edge_count_begin = r.array<uint64_t>("EDGECBEG", g.edges.size() + 1);
  g.edge_count_predicate = r.array<uint32_t>("EDGECPRD");
  g.edge_count_value = r.array<uint64_t>("EDGECVAL", g.edge_count_predicate.size());
  if (g.edge_count_begin.front() != 0 || g.edge_count_begin.back() != g.edge_count_predicate.size() ||
      !std::is_sorted(g.edge_count_begin.begin(), g.edge_count_begin.end()))
    r.fail(r.offset_of("EDGECBEG"), "per-edge count ranges are not consistent");
  for (uint32_t p : g.edge_count_predicate)
    if (p >= g.predicates.size()) r.fail(r.offset_of("EDGECPRD"), "predicate id out of range");
  if (r.has("EDGECFWD")) {
    g.edge_count_forward = r.array<uint64_t>("EDGECFWD", g.edge_count_value.size());
    for (size_t k = 0; k < g.edge_count_forward.size(); ++k)
      if (g.edge_count_forward[k] > g.edge_count_value[k])
        r.fail(r.offset_of("EDGECFWD") + k * 8, "a count's forward part exceeds the count");
  }
}

// The stored adjacency must be the one the edge list builds.
void read_graph_adjacency(const Reader& r, CooccurrenceGraph& g) {
  const uint64_t ne = g.edges.size();
  g.row_begin = r.array<uint64_t>("ADJROWBG", g.categories.size() + 1);
  g.col = r.array<uint32_t>("ADJCOLMN", 2 * ne);
  g.entry_edge = r.array<uint32_t>("ADJEDGES", 2 * ne);
  CooccurrenceGraph check;
  check.categories.resize(g.categories.size());
  check.edges = g.edges;
  check.build_adjacency();
  if (check.row_begin != g.row_begin || check.col != g.col || check.entry_edge != g.entry_edge)
    r.fail(r.offset_of("ADJROWBG"), "the adjacency does not match the edge list");
}

// The link split: its settings, a partition of the edges, and negative pairs in range.
void read_graph_split(const Reader& r, CooccurrenceGraph& g) {
  const uint64_t n = g.categories.size(), ne = g.edges.size();
  const auto cfg = r.array<uint64_t>("SPLITCFG", 4);
  std::memcpy(&g.split.train_fraction, &cfg[0], 8);
  std::memcpy(&g.split.val_fraction, &cfg[1], 8);
  std::memcpy(&g.split.test_fraction, &cfg[2], 8);
  g.split.seed = cfg[3];
  g.split.train_edges = r.array<uint32_t>("SPLITTRN");
  g.split.val_edges = r.array<uint32_t>("SPLITVAL");
  g.split.test_edges = r.array<uint32_t>("SPLITTST");
  std::vector<uint8_t> seen(ne, 0);
  for (const auto* part : {&g.split.train_edges, &g.split.val_edges, &g.split.test_edges})
    for (uint32_t e : *part) {
      if (e >= ne || seen[e])
        r.fail(r.offset_of("SPLITTRN"), "the split's edge lists are not a partition of the edges");
      seen[e] = 1;
    }
  if (std::find(seen.begin(), seen.end(), 0) != seen.end())
    r.fail(r.offset_of("SPLITTRN"), "the split leaves some edges out");
  for (const char* tag : {"NEGVALID", "NEGTESTS"}) {
    auto neg = pairs_of(r.array<uint32_t>(tag));
    for (const auto& [u, v] : neg)
      if (!(u < v && v < n)) r.fail(r.offset_of(tag), std::string(tag) + ": negative pair out of range");
    (std::string(tag) == "NEGVALID" ? g.split.val_negatives : g.split.test_negatives) = std::move(neg);
  }
}

}  // namespace

std::string serialize_graph(const CooccurrenceGraph& g) {
  Writer w;
  w.section("METAJSON", g.metadata_json);
  w.section("CATNAMES", Writer::strings(g.categories));
  w.section("CATFREQS", Writer::pod(g.category_frequency));
  w.section("PREDNAME", Writer::strings(g.predicates));
  w.section("PREDSPAT", Writer::pod(g.predicate_spatial));
  w.section("EDGEPAIR", Writer::pod(flatten(g.edges)));
  w.section("EDGECBEG", Writer::pod(g.edge_count_begin));
  w.section("EDGECPRD", Writer::pod(g.edge_count_predicate));
  w.section("EDGECVAL", Writer::pod(g.edge_count_value));
  if (!g.edge_count_forward.empty()) w.section("EDGECFWD", Writer::pod(g.edge_count_forward));
  w.section("ADJROWBG", Writer::pod(g.row_begin));
  w.section("ADJCOLMN", Writer::pod(g.col));
  w.section("ADJEDGES", Writer::pod(g.entry_edge));
  std::string cfg(32, '\0');
  std::memcpy(cfg.data(), &g.split.train_fraction, 8);
  std::memcpy(cfg.data() + 8, &g.split.val_fraction, 8);
  std::memcpy(cfg.data() + 16, &g.split.test_fraction, 8);
  std::memcpy(cfg.data() + 24, &g.split.seed, 8);
  w.section("SPLITCFG", cfg);
  w.section("SPLITTRN", Writer::pod(g.split.train_edges));
  w.section("SPLITVAL", Writer::pod(g.split.val_edges));
  w.section("SPLITTST", Writer::pod(g.split.test_edges));
  w.section("NEGVALID", Writer::pod(flatten(g.split.val_negatives)));
  w.section("NEGTESTS", Writer::pod(flatten(g.split.test_negatives)));
  return w.finish();
}

CooccurrenceGraph deserialize_graph(std::string_view bytes, const std::string& name) {
  Reader r(bytes, name);
  CooccurrenceGraph g;
  read_graph_nodes(r, g);
  read_graph_edges(r, g);
  read_graph_edge_counts(r, g);
  read_graph_adjacency(r, g);
  read_graph_split(r, g);
  return g;
}

std::filesystem::path resolve_graph_path(const std::filesystem::path& p) {
  std::error_code ec;
  if (std::filesystem::is_directory(p, ec)) return p / "graph.gnng";
  return p;
}

CooccurrenceGraph load_graph(const std::filesystem::path& path) {
  const auto file = resolve_graph_path(path);
  const std::string bytes = read_whole_file(file);
  return deserialize_graph(bytes, file.string());
}

}  // namespace gnnav::dataset
