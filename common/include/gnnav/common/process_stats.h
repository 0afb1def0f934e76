#pragma once
// What the process has used so far, for reports (peak_rss_bytes) and benchmarks.
#include <cstdint>

namespace gnnav {

// Peak resident set size of this process in bytes (getrusage ru_maxrss), 0 if unknown.
uint64_t peak_rss_bytes();
// Minor page faults of this process so far (getrusage ru_minflt): each one a fresh page the
// kernel had to hand out and zero. A loop that reuses its buffers adds none.
uint64_t minor_page_faults();

}  // namespace gnnav
