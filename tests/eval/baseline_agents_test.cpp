// The search methods on small hand-made floorplans: COS-POMDP's belief update against a
// posterior worked out by hand, what the correlated classes buy COS-POMDP over Target-POMDP,
// Greedy-NBV's choice of viewpoint, the confirmation guard, and every searcher finding a
// visible target without a false Done on a hidden one.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <memory>

#include "gnnav/eval/area_priors.h"
#include "gnnav/eval/cos_pomdp_agent.h"
#include "gnnav/eval/greedy_nbv_agent.h"
#include "gnnav/eval/search_agents.h"
#include "gnnav/eval/target_belief.h"
#include "gnnav/runtime/runtime_model.h"
#include "test_data.h"
#include "toy_world.h"

namespace gnnav::eval {
namespace {

using runtime::Action;
using runtime::Cell;
using runtime::Pose;
using toy::at;
using toy::object;
using toy::room;

constexpr double kPi = 3.14159265358979323846;

sim::ThorObject counter(const std::string& id, double x, double z) {
  sim::ThorObject o = object(id, "CounterTop", x, z, 0.9);
  o.receptacle = true;
  return o;
}

int support_index(const TargetBelief& b, Cell c) {
  for (size_t k = 0; k < b.support().size(); ++k)
    if (b.support()[k] == c) return static_cast<int>(k);
  return -1;
}

// A 5x5 room with no margin and three counters: the support is their three cells. The robot at
// the centre faces +x, so only counter A (0.5 m ahead) is in view.
//   step 1, nothing seen:   l(A) = 1 - TP = 0.2, l(B) = l(C) = 1 - FP = 0.9
//                           b = (0.2, 0.9, 0.9) / 2.0 = (0.1, 0.45, 0.45)
//   step 2, a detection at A's centre: l(A) = TP N(0; 0.5 cell) = 0.8 / (2 pi 0.25) = 0.50930,
//                           l(B) = l(C) = FP / |FOV| = 0.1 / (pi 1^2 / 4 / 0.25^2) = 0.0079577
//                           b(A) = 0.1 * 0.50930 / (0.1 * 0.50930 + 2 * 0.45 * 0.0079577) = 0.87671
TEST(TargetBelief, UpdatesAsTheHandWorkedPosterior) {
  sim::ThorScene s;
  s.name = "FloorPlan1";
  s.objects = {counter("A", 1.0, 0.5), counter("B", 0.5, 1.0), counter("C", 0.0, 0.0)};
  const sim::SearchWorld w(s, room(5, 5, 0));
  TargetBelief b(w, "Apple", runtime::DetectorRates{0.8, 0.1, 1.0});
  ASSERT_EQ(b.support().size(), 3u);
  const int a = support_index(b, at(w, 1.0, 0.5)), bb = support_index(b, at(w, 0.5, 1.0)),
            c = support_index(b, at(w, 0.0, 0.0));
  ASSERT_TRUE(a >= 0 && bb >= 0 && c >= 0);
  for (double p : b.probabilities()) EXPECT_NEAR(p, 1.0 / 3, 1e-12);
  sim::Observation o;
  o.pose = {at(w, 0.5, 0.5), 0};
  b.update(o);
  EXPECT_NEAR(b.probabilities()[static_cast<size_t>(a)], 0.1, 1e-12);
  EXPECT_NEAR(b.probabilities()[static_cast<size_t>(bb)], 0.45, 1e-12);
  EXPECT_NEAR(b.probabilities()[static_cast<size_t>(c)], 0.45, 1e-12);
  o.detections = {{"Apple", {1.0, 0.5}, 0.9, 0}};
  b.update(o);
  const double la = 0.8 / (2 * kPi * 0.25), lo = 0.1 / (kPi / 4 / 0.0625);
  EXPECT_NEAR(la, 0.50930, 1e-5);
  EXPECT_NEAR(lo, 0.0079577, 1e-7);
  EXPECT_NEAR(b.probabilities()[static_cast<size_t>(a)], 0.87671, 1e-5);
  EXPECT_NEAR(b.probabilities()[static_cast<size_t>(bb)], 0.061644, 1e-5);
  EXPECT_EQ(b.argmax(), a);
}

// A corridor 5 m long with counters along its far wall. The apple (seen within 0.75 m) stands
// next to a microwave that is seen from 4 m. COS-POMDP, told that the two go together, finds
// the apple in fewer steps than Target-POMDP, over the same episodes.
TEST(CosPomdp, CorrelationsFindTheTargetInFewerStepsThanTargetPomdp) {
  const auto params = runtime::DetectorProfile::parse(
      "scene_type,class,TP,FN,TP_rate,FP,FP_off,TN,FP_rate,dist\n"
      "kitchen,Apple,9,1,0.9,1,1,99,0.01,0.75\n"
      "kitchen,Microwave,19,1,0.95,1,1,99,0.01,4.0\n",
      "t.csv");
  int steps_cos = 0, steps_target = 0, found_cos = 0, found_target = 0;
  for (double apple_x : {1.5, 2.5, 3.5, 4.5}) {
    sim::ThorScene s;
    s.name = "FloorPlan1";
    for (int i = 0; i < 20; ++i) s.objects.push_back(counter("C" + std::to_string(10 + i), 0.25 * i, 1.5));
    s.objects.push_back(object("Apple|1", "Apple", apple_x, 1.5, 0.1));
    sim::ThorObject mw = object("Microwave|1", "Microwave", apple_x + 0.25, 1.5, 0.35);
    s.objects.push_back(mw);
    const sim::SearchWorld w(s, room(20, 6));
    const sim::DetectorSimulator detector(w, params, false);
    const std::vector<TargetBelief::Correlated> corr = {
        {Correlation{"Microwave", 0.5}, params.get("kitchen", "Microwave")}};
    for (uint64_t seed : {1, 2, 3}) {
      sim::Episode e;
      e.scene = s.name;
      e.target = "Apple";
      e.start = {at(w, 0, 0.25), 0};
      e.seed = seed;
      e.shortest_m = *w.shortest_path_m(e.start.cell, w.objects_of_type("Apple"));
      CosPomdpAgent cos(w, "Apple", params.get("kitchen", "Apple"), corr, seed);
      CosPomdpAgent target(w, "Apple", params.get("kitchen", "Apple"), {}, seed);
      const auto rc = sim::run_episode(w, e, cos, detector, 100), rt = sim::run_episode(w, e, target, detector, 100);
      steps_cos += rc.success ? rc.steps : 100, found_cos += rc.success;
      steps_target += rt.success ? rt.steps : 100, found_target += rt.success;
    }
  }
  std::printf("COS-POMDP %d steps %d found; Target-POMDP %d steps %d found\n", steps_cos, found_cos, steps_target,
              found_target);
  EXPECT_LT(steps_cos, steps_target) << "COS-POMDP " << found_cos << " found, Target-POMDP " << found_target;
  EXPECT_GE(found_cos, found_target);
}

// Greedy-NBV drives to the viewpoint of the most belief mass, even when it is farther: 90% of
// the prior on a cell 2.75 m away, 10% on one next to the robot.
TEST(GreedyNbv, ChoosesTheViewpointWithTheMostBeliefMass) {
  sim::ThorScene s;
  s.name = "FloorPlan1";
  const sim::SearchWorld w(s, room(12, 3));
  const runtime::DetectorRates d{0.8, 0.01, 1.5};
  const TargetBelief shape(w, "Apple", d);
  const Cell far = at(w, 2.75, -0.25), near = at(w, 0.25, -0.25);
  std::vector<double> prior(shape.support().size(), 0.0);
  prior[static_cast<size_t>(support_index(shape, far))] = 0.9;
  prior[static_cast<size_t>(support_index(shape, near))] = 0.1;
  for (uint64_t seed : {1, 2, 3, 4, 5}) {
    GreedyNbvAgent agent(w, "Apple", d, {}, seed, prior);
    const auto v = agent.best_viewpoint({at(w, 0, 0), 0});
    ASSERT_TRUE(v.has_value());
    EXPECT_EQ(v->cell, at(w, 2.75, 0)) << seed;  // the reachable cell nearest the far cell
    EXPECT_EQ(v->heading, 6) << seed;            // facing -z, towards it
  }
}

// Says Done at once, every time.
class SaysDone : public sim::SearchAgent {
 public:
  std::optional<Action> act(const sim::Observation&) override { return std::nullopt; }
};

TEST(ConfirmationGuard, LooksAgainUntilTheTargetIsSeenTwiceAtOnePlace) {
  sim::ThorScene s;
  s.name = "FloorPlan1";
  s.objects = {object("Apple|1", "Apple", 0.75, 0.0, 0.1)};
  const sim::SearchWorld w(s, room(6, 3));
  const runtime::DetectorProfile params;
  const sim::DetectorSimulator ideal(w, params, true);
  sim::Episode e;
  e.scene = s.name;
  e.target = "Apple";
  e.start = {at(w, 0.25, 0), 0};
  ConfirmationGuard guard(w, std::make_unique<SaysDone>(), "Apple", 2);
  const auto r = sim::run_episode(w, e, guard, ideal, 100);
  EXPECT_TRUE(r.success);
  EXPECT_EQ(r.steps, 3);          // RotateLeft, RotateRight (unseen by the agent), then Done on the second sighting
  e.start = {at(w, 0.25, 0), 4};  // facing away: Done is never let through
  ConfirmationGuard blind(w, std::make_unique<SaysDone>(), "Apple", 2);
  const auto r2 = sim::run_episode(w, e, blind, ideal, 20);
  EXPECT_FALSE(r2.done);
  EXPECT_EQ(r2.steps, 20);
  ConfirmationGuard one(w, std::make_unique<SaysDone>(), "Apple", 1);
  e.start = {at(w, 0.25, 0), 0};
  EXPECT_EQ(sim::run_episode(w, e, one, ideal, 100).steps, 1);
}

// Every method, in a kitchen where the apple is in view from the start and in one where it is
// shut in a cabinet: each finds the visible apple, and none says Done on the hidden one (the
// detector reports a false apple now and then: a method that trusts one sighting would stop).
TEST(SearchAgents, EveryMethodFindsAVisibleTargetAndNoneClaimsAHiddenOne) {
  const auto model = runtime::RuntimeModel::load(::gnnav::testing::fixtures() / "models" / "tiny.safetensors");
  const sim::CategoryOf categories = {{"Apple", 1}, {"CounterTop", 2}, {"Cabinet", 3}, {"Fridge", 4}};
  TypeScores table;
  table.add("Apple", "CounterTop", 5);
  const auto params = runtime::DetectorProfile::parse(
      "scene_type,class,TP,FN,TP_rate,FP,FP_off,TN,FP_rate,dist\nkitchen,Apple,9,1,0.9,1,1,99,0.02,1.5\n", "t.csv");
  for (bool visible : {true, false}) {
    sim::ThorScene s;
    s.name = "FloorPlan1";
    sim::ThorObject cab = object("Cabinet|1", "Cabinet", 1.75, 0.75, 0.25, 0.1);
    cab.pickupable = false;
    cab.openable = true;
    cab.receptacle = true;
    sim::ThorObject apple = object("Apple|1", "Apple", visible ? 0.75 : 1.75, visible ? 0.0 : 0.75, 0.1);
    if (!visible) apple.parents = {"Cabinet|1"};
    s.objects = {apple, cab, counter("CounterTop|1", 1.75, 0.0), counter("Fridge|1", 0.0, 0.75)};
    const sim::SearchWorld w(s, room(8, 4));
    const sim::DetectorSimulator detector(w, params, false, {"Apple"});
    const runtime::DetectorRates td = params.get("kitchen", "Apple");
    for (uint64_t seed = 0; seed < 4; ++seed) {
      sim::Episode e;
      e.scene = s.name;
      e.target = "Apple";
      e.start = {at(w, 0.25, 0), 0};
      e.seed = seed;
      std::vector<std::pair<std::string, std::unique_ptr<sim::SearchAgent>>> agents;
      for (const auto& prior : area_priors()) {
        PriorInputs in;
        in.world = &w;
        in.target = "Apple";
        in.categories = &categories;
        in.seed = seed;
        in.start = e.start.cell;
        in.model = &model;
        in.vg_counts = &table;
        in.vg_support = &table;
        in.in_domain = &table;
        runtime::SearcherOptions so;
        so.max_steps = 60;
        agents.emplace_back(prior, make_searcher_agent(prior, in, so, td));
      }
      agents.emplace_back("target-pomdp", std::make_unique<CosPomdpAgent>(
                                              w, "Apple", td, std::vector<TargetBelief::Correlated>{}, seed));
      for (auto& [name, agent] : agents) {
        const auto r = sim::run_episode(w, e, *agent, detector, 60);
        if (visible)
          EXPECT_TRUE(r.success) << name << " seed " << seed << ": " << r.steps << " steps";
        else
          EXPECT_FALSE(r.done) << name << " seed " << seed << " said Done on a false apple at step " << r.steps;
      }
    }
  }
}

}  // namespace
}  // namespace gnnav::eval
