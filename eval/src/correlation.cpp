#include "gnnav/eval/correlation.h"

#include <cmath>

namespace gnnav::eval {

std::optional<double> mean_instance_distance(const std::vector<const sim::ThorScene*>& scenes, const std::string& a,
                                             const std::string& b) {
  double sum = 0;
  long n = 0;
  for (const sim::ThorScene* s : scenes)
    for (const auto& x : s->objects) {
      if (x.type != a) continue;
      for (const auto& y : s->objects) {
        if (y.type != b || &x == &y) continue;
        sum += std::hypot(static_cast<double>(x.position.x() - y.position.x()),
                          static_cast<double>(x.position.z() - y.position.z()));
        ++n;
      }
    }
  if (n == 0) return std::nullopt;
  return sum / static_cast<double>(n);
}

}  // namespace gnnav::eval
