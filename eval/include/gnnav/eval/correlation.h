#pragma once
// COS-POMDP's spatial correlation between a target class and a correlated class, from the mean
// distance mu between their instances: if mu < 2.0 m the two are "close" and
//   f(s_i | s_t) = 1 where dist(s_t, s_i) < mu,
// otherwise "far" and f = 1 where dist(s_t, s_i) >= mu; f is normalised over s_i.
// "Correct" correlations measure mu in the test floorplan itself; "estimated" ones pool the
// floorplans 1-20 of the same room type (never the test floorplans 21-30).
#include <optional>
#include <string>
#include <vector>

#include "gnnav/sim/thor_scene.h"

namespace gnnav::eval {

struct Correlation {
  std::string cls;    // the correlated class
  double mean_m = 0;  // mu
  bool close() const { return mean_m < kCloseBelow_m; }
  static constexpr double kCloseBelow_m = 2.0;
  // f(s_i | s_t) before normalisation, for the distance between the two cells' centres.
  bool related(double distance_m) const { return close() ? distance_m < mean_m : distance_m >= mean_m; }
};

// The mean 2D distance between instances of `a` and `b` over the given floorplans (every
// instance pair in each floorplan that has both); nullopt when no floorplan has both.
std::optional<double> mean_instance_distance(const std::vector<const sim::ThorScene*>& scenes, const std::string& a,
                                             const std::string& b);

}  // namespace gnnav::eval
