#pragma once
// The graph file (graph.gnng), version 1. All integers little-endian; every section starts on
// an 8-byte boundary.
//
//   offset  size  field
//   0       8     magic "GNNAVGRF"
//   8       4     u32 format version (1)
//   12      4     u32 number of sections S
//   16      8     u64 file size in bytes
//   24      4     u32 CRC-32 (zlib) of bytes [64, file size)
//   28      4     u32 header size (64)
//   32      32    reserved, zero
//   64      24*S  section table: 8-byte ASCII tag, u64 offset, u64 size
//   ...           sections
//
//   tag       contents
//   METAJSON  build settings as UTF-8 JSON (no paths or times)
//   CATNAMES  string table: u64 n, u64 offsets[n+1] into the bytes that follow
//   CATFREQS  u64[n] category frequencies
//   PREDNAME  string table of the P counted predicates
//   PREDSPAT  u8[P] 1 = spatial
//   EDGEPAIR  u32[2E] (u, v), u < v, sorted
//   EDGECBEG  u64[E+1] per-edge ranges into EDGECPRD/EDGECVAL
//   EDGECPRD  u32[K] predicate ids;  EDGECVAL  u64[K] counts
//   EDGECFWD  u64[K] of each count, how many had u as the subject (optional: graphs built
//             before it was recorded have no direction)
//   ADJROWBG  u64[n+1];  ADJCOLMN  u32[2E];  ADJEDGES  u32[2E]   symmetric CSR
//   SPLITCFG  f64 train, f64 val, f64 test fractions, u64 seed
//   SPLITTRN, SPLITVAL, SPLITTST  u32[] edge ids;  NEGVALID, NEGTESTS  u32[2k] pairs
//
// Loading is linear in the file size and checks everything it reads: sizes, bounds, the CRC,
// sortedness, and that the adjacency is exactly the one the edge list implies.
#include <filesystem>
#include <string>

#include "gnnav/dataset/cooccurrence_graph.h"

namespace gnnav::dataset {

inline constexpr uint32_t kGraphFormatVersion = 1;

// The file's bytes; the same graph always gives the same bytes.
std::string serialize_graph(const CooccurrenceGraph& graph);
// Parses and validates; `name` is used in error messages ("NAME: byte N: ...").
CooccurrenceGraph deserialize_graph(std::string_view bytes, const std::string& name);

CooccurrenceGraph load_graph(const std::filesystem::path& path);
// Accepts the graph file or the directory `gnnav graph --out` wrote (DIR/graph.gnng).
std::filesystem::path resolve_graph_path(const std::filesystem::path& file_or_dir);

}  // namespace gnnav::dataset
