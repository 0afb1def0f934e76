#pragma once
// A home's memory on disk: one file per home, versioned, with a checksum, replaced atomically.
//
// Layout, little-endian:
//   "GNNAVMEM"      8 bytes, the magic
//   u32 version     kHomeMemoryVersion
//   u64 fingerprint the home's (home_fingerprint)
//   u32 labels, then per label:  u16 length, bytes
//   u32 places, then per place:  u16 length, bytes
//   u32 records, then per record: u32 label index, u32 place index, f64 day, u8 flags
//                                 (bit 0: a miss; bit 1: a position follows), [3 x f32 position]
//   u64 FNV-1a of every byte before it
// A reader refuses a file that is cut short, has another magic or version, fails its checksum,
// holds an index out of range, or (when an expected fingerprint is given) was made in another
// home; the error names the file and the byte offset. The robot then goes on with the prior
// alone: a bad memory never stops a search.
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "gnnav/runtime/home_memory.h"

namespace gnnav::runtime {

inline constexpr uint32_t kHomeMemoryVersion = 1;

std::string serialize_home_memory(const HomeMemory& memory);
// `name` is what errors call the bytes (the file's path).
HomeMemory parse_home_memory(std::string_view bytes, const std::string& name,
                             std::optional<uint64_t> expected_home = std::nullopt, HomeMemoryOptions options = {});

// Writes to a temporary sibling and renames it into place. Throws gnnav::Error.
void save_home_memory(const HomeMemory& memory, const std::filesystem::path& path);
HomeMemory load_home_memory(const std::filesystem::path& path, std::optional<uint64_t> expected_home = std::nullopt,
                            HomeMemoryOptions options = {});

}  // namespace gnnav::runtime
