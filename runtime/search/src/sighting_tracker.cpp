#include "gnnav/runtime/sighting_tracker.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace gnnav::runtime {

double Sighting::probability() const { return 1.0 / (1.0 + std::exp(-log_odds)); }

SightingTracker::SightingTracker(const DetectorRates& rates, double same_place_m, double area_m2, double fov_deg)
    : rates_(rates), same_place_m_(same_place_m) {
  const double disc = std::numbers::pi * same_place_m * same_place_m;
  prior_ = std::clamp(disc / std::max(area_m2, disc), 1e-6, 0.5);
  const double sector = 0.5 * (fov_deg * std::numbers::pi / 180) * rates.range_m * rates.range_m;
  // A detector with no false positives still gets a floor: a log-likelihood ratio stays finite.
  q_ = std::clamp(rates.false_positive * std::min(1.0, disc / sector), 1e-6, 1.0 - 1e-6);
}

void SightingTracker::observe(const ViewGeometry& view, const Pose& pose,
                              const std::vector<std::array<double, 2>>& detections) {
  auto apart = [](const std::array<double, 2>& a, const std::array<double, 2>& b) {
    return std::hypot(a[0] - b[0], a[1] - b[1]);
  };
  auto chance = [&](const std::array<double, 2>& xz) {
    return std::clamp(rates_.detection_probability(view.distance(pose, xz)), 1e-9, 1.0 - 1e-9);
  };
  // Each detection is a hit of the nearest sighting within r (whatever the robot's model of
  // sight says: the detector saw it), or a new sighting.
  std::vector<char> hit(sightings_.size(), 0);
  std::vector<std::array<double, 2>> fresh;
  for (const auto& d : detections) {
    int nearest = -1;
    double best = same_place_m_;
    for (size_t k = 0; k < sightings_.size(); ++k)
      if (!hit[k] && apart(d, sightings_[k].xz) <= best)
        best = apart(d, sightings_[k].xz), nearest = static_cast<int>(k);
    if (nearest < 0) {
      fresh.push_back(d);
      continue;
    }
    Sighting& s = sightings_[static_cast<size_t>(nearest)];
    hit[static_cast<size_t>(nearest)] = 1;
    const double p = chance(d);
    s.xz = d;
    s.log_odds += std::log((p + (1 - p) * q_) / q_);
    ++s.hits;
  }
  // A place in view within reach that was not seen again: a miss.
  for (size_t k = 0; k < sightings_.size(); ++k) {
    Sighting& s = sightings_[k];
    if (hit[k] || !view.in_view(pose, s.xz, rates_.reach_m())) continue;
    s.log_odds += std::log(1 - chance(s.xz));
    ++s.misses;
  }
  const double prior_log_odds = std::log(prior_ / (1 - prior_));
  std::erase_if(sightings_, [&](const Sighting& s) { return s.log_odds < prior_log_odds; });
  for (const auto& d : fresh) {
    const double p = chance(d);
    sightings_.push_back({d, prior_log_odds + std::log((p + (1 - p) * q_) / q_), 1, 0});
  }
}

const Sighting* SightingTracker::best() const {
  const Sighting* out = nullptr;
  for (const Sighting& s : sightings_)
    if (!out || s.log_odds > out->log_odds) out = &s;
  return out;
}

}  // namespace gnnav::runtime
