#pragma once
// FNV-1a, 64-bit: a content fingerprint for model metadata (the training data, the node
// features) and the model file's integrity check. Not cryptographic: it catches corruption and
// mix-ups, not tampering.
#include <cstdint>
#include <cstdio>
#include <string>
#include <string_view>

namespace gnnav {

inline uint64_t fnv1a64(std::string_view bytes, uint64_t h = 0xcbf29ce484222325ull) {
  for (unsigned char c : bytes) h = (h ^ c) * 0x100000001b3ull;
  return h;
}

inline std::string hex64(uint64_t v) {
  char buf[17];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(v));
  return buf;
}

}  // namespace gnnav
