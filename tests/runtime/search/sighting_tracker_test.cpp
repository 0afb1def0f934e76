// Verification before Done: the log-odds of a sighting move by the likelihood ratios the header
// of sighting_tracker.h derives, so a noisy detector needs more sightings than a clean one, a
// miss takes one back, and a false detection that is not seen again is dropped.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "gnnav/runtime/sighting_tracker.h"

namespace gnnav::runtime {
namespace {

// A 4 x 4 m empty room; the robot at (0.125, 0.125) facing +x, the place 0.5 m ahead.
ViewGeometry open_room() { return ViewGeometry(OccupancyGrid(0, 0, 0.25, 16, 16, CellState::kFree), {}, 90); }

TEST(SightingTracker, HitsRaiseAndMissesLowerTheOddsByTheDetectorsRates) {
  const ViewGeometry view = open_room();
  const Pose robot{{0, 0}, 0};
  const std::array<double, 2> place{0.625, 0.125};
  const DetectorRates rates{0.7, 0.05, 1.8, false};
  SightingTracker t(rates, 0.5, 16.0, 90);
  const double disc = std::numbers::pi * 0.25;
  EXPECT_NEAR(t.prior(), disc / 16.0, 1e-12);
  EXPECT_NEAR(t.false_hit_chance(), 0.05 * disc / (0.25 * std::numbers::pi * 1.8 * 1.8), 1e-12);
  const double q = t.false_hit_chance(), lr_hit = (0.7 + 0.3 * q) / q;
  auto odds = [](double p) { return p / (1 - p); };
  t.observe(view, robot, {place});
  ASSERT_EQ(t.sightings().size(), 1u);
  EXPECT_NEAR(odds(t.best()->probability()), odds(t.prior()) * lr_hit, 1e-9);
  t.observe(view, robot, {});  // in view, not seen: x (1 - TP)
  EXPECT_NEAR(odds(t.best()->probability()), odds(t.prior()) * lr_hit * 0.3, 1e-9);
  t.observe(view, robot, {{0.7, 0.1}});  // within 0.5 m: the same sighting
  ASSERT_EQ(t.sightings().size(), 1u);
  EXPECT_EQ(t.best()->hits, 2);
  EXPECT_GT(t.best()->probability(), 0.95);
}

TEST(SightingTracker, ANoisierDetectorNeedsMoreSightingsAndAFalseOneIsDropped) {
  const ViewGeometry view = open_room();
  const Pose robot{{0, 0}, 0};
  const std::array<double, 2> place{0.625, 0.125};
  auto hits_to = [&](double fp, double p) {
    SightingTracker t({0.7, fp, 1.8, false}, 0.5, 16.0, 90);
    for (int k = 1; k <= 10; ++k) {
      t.observe(view, robot, {place});
      if (t.best()->probability() >= p) return k;
    }
    return 99;
  };
  EXPECT_LT(hits_to(0.001, 0.99), hits_to(0.3, 0.99));
  SightingTracker t({0.7, 0.05, 1.8, false}, 0.5, 16.0, 90);
  t.observe(view, robot, {place});
  for (int k = 0; k < 4 && !t.sightings().empty(); ++k) t.observe(view, robot, {});
  EXPECT_TRUE(t.sightings().empty()) << "a sighting missed four times in view is below its prior";
  // Out of view, a sighting keeps its odds: the robot turned away, nothing was learned.
  t.observe(view, robot, {place});
  const double before = t.best()->probability();
  t.observe(view, {{0, 0}, 4}, {});
  EXPECT_DOUBLE_EQ(t.best()->probability(), before);
}

}  // namespace
}  // namespace gnnav::runtime
