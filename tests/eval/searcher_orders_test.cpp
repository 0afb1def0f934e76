// What an order of the areas buys, on a toy floorplan where it must matter: a 10 m corridor
// with two counters at each end, the robot starting nearer the left ones and the apple on the
// far right one. The same searcher with another
// prior (eval/area_priors.h) on identical episodes: reading the answer (`truth`) must beat a
// random order (`shuffle`), and within a tight budget the right order must find the apple
// where the nearest-first order cannot.
#include <gtest/gtest.h>

#include "gnnav/eval/area_priors.h"
#include "gnnav/eval/search_agents.h"
#include "gnnav/sim/search_episode.h"
#include "toy_world.h"

namespace gnnav::eval {
namespace {

sim::ThorObject counter(const std::string& id, double x) {
  sim::ThorObject o = toy::object(id, "CounterTop", x, 1.5, 0.9, 0.5);
  o.pickupable = false;
  o.receptacle = true;
  return o;
}

class Corridor : public ::testing::Test {
 protected:
  Corridor() : world_(scene(), toy::room(41, 6)), detector_(world_, profile_, true) {}

  static sim::ThorScene scene() {
    sim::ThorScene s;
    s.name = "FloorPlan1";
    for (double x : {0.5, 2.5, 7.5, 9.5})
      s.objects.push_back(counter("CounterTop|" + std::to_string(s.objects.size()), x));
    sim::ThorObject apple = toy::object("Apple|1", "Apple", 9.5, 1.5, 0.1);
    apple.position.y() = 0.95f, apple.box_center.y() = 0.95f;  // on the last counter's top
    apple.parents = {"CounterTop|3"};
    apple.parent = 3;
    s.objects.push_back(apple);
    return s;
  }

  sim::EpisodeResult run(const std::string& prior, uint64_t seed, int budget, double prior_weight = 1.0) {
    sim::Episode e;
    e.scene = "FloorPlan1";
    e.target = "Apple";
    e.start = {toy::at(world_, 4.5, 0.0), 0};
    e.seed = seed;
    e.shortest_m = *world_.shortest_path_m(e.start.cell, {4});
    PriorInputs in;
    in.world = &world_;
    in.target = "Apple";
    in.categories = &categories_;
    in.seed = seed;
    in.start = e.start.cell;
    runtime::SearcherOptions o;
    o.max_steps = budget;
    o.prior_weight = prior_weight;
    runtime::DetectorRates rates{0.99, 0.001, 1.5, true};
    auto agent = make_searcher_agent(prior, in, o, rates);
    return sim::run_episode(world_, e, *agent, detector_, budget);
  }

  sim::SearchWorld world_;
  runtime::DetectorProfile profile_;  // the simulator holds a reference
  sim::DetectorSimulator detector_;
  sim::CategoryOf categories_{{"Apple", 1}, {"CounterTop", 2}};
};

TEST_F(Corridor, ReadingTheAnswerBeatsARandomOrder) {
  double truth_spl = 0, shuffle_spl = 0;
  int truth_steps = 0, shuffle_steps = 0;
  for (uint64_t seed = 0; seed < 8; ++seed) {
    const sim::EpisodeResult t = run("truth", seed, 200), s = run("shuffle", seed, 200);
    ASSERT_TRUE(t.success) << "seed " << seed;
    truth_spl += t.spl, shuffle_spl += s.spl;
    truth_steps += t.steps, shuffle_steps += s.steps;
  }
  EXPECT_GT(truth_spl, 1.25 * shuffle_spl);  // a random order goes left first about half the time
  EXPECT_LT(truth_steps, shuffle_steps);
}

TEST_F(Corridor, WithinATightBudgetTheRightOrderFindsWhatNearestFirstCannot) {
  const int budget = 40;  // the drive to the right end and a look, not the detour to the left first
  const sim::EpisodeResult t = run("truth", 0, budget), n = run("nearest", 0, budget);
  EXPECT_TRUE(t.success) << t.steps << " steps";
  EXPECT_FALSE(n.success) << n.steps << " steps";
  // With the prior barely weighed (α → 0) the searcher is nearest-first whatever the prior.
  const sim::EpisodeResult flat = run("truth", 0, budget, 0.0);
  EXPECT_EQ(flat.steps, n.steps);
  EXPECT_EQ(flat.success, n.success);
}

}  // namespace
}  // namespace gnnav::eval
