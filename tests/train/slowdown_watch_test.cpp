// The trainer's contention warning (slowdown_watch.h): a run whose epochs become several times
// slower is reported once, with the factor; a steady run, one slow epoch, or a slow start is not.
#include "gnnav/train/slowdown_watch.h"

#include <gtest/gtest.h>

namespace gnnav::train {
namespace {

TEST(SlowdownWatch, ReportsASustainedSlowdownOnceWithItsFactor) {
  SlowdownWatch w;
  for (int i = 0; i < 30; ++i) EXPECT_EQ(w.add(0.1), 0) << i;
  double reported = 0;
  int reports = 0;
  for (int i = 0; i < 40; ++i)
    if (const double f = w.add(0.9); f > 0) reported = f, ++reports;
  EXPECT_EQ(reports, 1);
  EXPECT_NEAR(reported, 9.0, 1e-9);
  EXPECT_NEAR(w.fastest(), 0.1, 1e-12);
  EXPECT_NEAR(w.current(), 0.9, 1e-12);
}

TEST(SlowdownWatch, ASteadyRunASpikeOrASlowStartIsNoSlowdown) {
  SlowdownWatch steady;
  for (int i = 0; i < 100; ++i) EXPECT_EQ(steady.add(0.1 + 0.02 * (i % 3)), 0);
  SlowdownWatch spike;
  for (int i = 0; i < 50; ++i) EXPECT_EQ(spike.add(i == 20 || i == 21 ? 5.0 : 0.1), 0) << i;  // a checkpoint, twice
  SlowdownWatch warm;
  for (int i = 0; i < 50; ++i) EXPECT_EQ(warm.add(i < 12 ? 1.0 : 0.1), 0) << i;  // first epochs slow, then fast
  SlowdownWatch twice;                                                           // only the first slowdown is reported
  int reports = 0;
  for (int phase = 0; phase < 4; ++phase)
    for (int i = 0; i < 20; ++i) reports += twice.add(phase % 2 ? 1.0 : 0.1) > 0;
  EXPECT_EQ(reports, 1);
}

}  // namespace
}  // namespace gnnav::train
