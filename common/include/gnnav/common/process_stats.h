#pragma once
// What the process has used so far, for reports (peak_rss_bytes) and benchmarks.
#include <cstdint>

namespace gnnav {

// Peak resident set size of this process in bytes (getrusage ru_maxrss), 0 if unknown.
uint64_t peak_rss_bytes();

}  // namespace gnnav
