#include "gnnav/common/process_stats.h"

#include <sys/resource.h>

namespace gnnav {

uint64_t peak_rss_bytes() {
  struct rusage u {};
  if (getrusage(RUSAGE_SELF, &u) != 0) return 0;
  return static_cast<uint64_t>(u.ru_maxrss) * 1024u;  // Linux reports kilobytes
}

uint64_t minor_page_faults() {
  struct rusage u {};
  if (getrusage(RUSAGE_SELF, &u) != 0) return 0;
  return static_cast<uint64_t>(u.ru_minflt);
}

}  // namespace gnnav
