#pragma once
// Sure before "found": how likely the target really is where the detector said it saw it.
//
// A sighting is a place (x, z) where the detector reported the target. For each one the tracker
// keeps the log-odds of H = "the target is within r = same_place_m of the place", updated at
// every frame in which the place is in view (view_geometry.h) within the detector's reach:
//   - a detection of the target within r of it (a hit):
//         LR = P(hit | H) / P(hit | not H) = (p + (1 - p) q) / q
//   - none (a miss):
//         LR = (1 - p)(1 - q) / (1 - q) = 1 - p
// where p is the detection chance at that distance (the fan-far rate, detector_profile.h) and q
// the chance that a false detection of the class lands within r of the place: the class's
// false-positive rate times the share of the view's sector (radius: the class's range) that the
// disc of radius r covers, q = FP · min(1, π r² / (½ θ R²)). Before its first hit a place has the
// prior P(H) = π r² / A, A the floor area the target could lie in (the map's free cells and the
// known furniture's footprints): the detector's word alone, nothing from the learned prior, so a
// wrong prior cannot make a false sighting look true. A detector with few false positives
// (small q) confirms in one or two hits; a noisy one needs more, and each miss takes one back.
//
// A detection within r of a live sighting is a hit of the nearest one; any other starts a new
// sighting. A sighting whose probability falls below its prior is dropped.
#include <array>
#include <vector>

#include "gnnav/runtime/detector_profile.h"
#include "gnnav/runtime/view_geometry.h"

namespace gnnav::runtime {

struct Sighting {
  std::array<double, 2> xz{};  // where the target was seen (the latest hit)
  double log_odds = 0;
  int hits = 0, misses = 0;
  double probability() const;
};

class SightingTracker {
 public:
  SightingTracker(const DetectorRates& rates, double same_place_m, double searchable_area_m2, double fov_deg);

  // One frame from `pose`: `detections` are the target detections (x, z) in it.
  void observe(const ViewGeometry& view, const Pose& pose, const std::vector<std::array<double, 2>>& detections);
  // The most probable live sighting, or null.
  const Sighting* best() const;
  const std::vector<Sighting>& sightings() const { return sightings_; }
  double prior() const { return prior_; }
  double false_hit_chance() const { return q_; }

 private:
  DetectorRates rates_;
  double same_place_m_, prior_, q_;
  std::vector<Sighting> sightings_;
};

}  // namespace gnnav::runtime
