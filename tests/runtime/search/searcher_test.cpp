// The searcher on a hand-made room: with equal shares it takes the nearest area, a strong prior
// sends it to the far one, a sighting is verified before Done and a false one is dropped, the
// budget is counted from the poses, and bad options are refused by name.
#include <gtest/gtest.h>

#include <memory>

#include "gnnav/common/error.h"
#include "gnnav/runtime/home_memory.h"
#include "gnnav/runtime/searcher.h"

namespace gnnav::runtime {
namespace {

constexpr int32_t kTarget = 7;

KnownObject table(const std::string& label, float x, float z) {
  KnownObject k;
  k.label = label;
  k.position = {x, 0.4f, z};
  k.box = Box3{{x - 0.25f, 0, z - 0.25f}, {x + 0.25f, 0.8f, z + 0.25f}};
  return k;
}

// A 6 x 2 m room; tables near the robot's start (x = 1 m) and at the far end (x = 5 m).
std::shared_ptr<const SearchMap> two_tables(DetectorRates rates = {0.7, 0.05, 1.5, false}) {
  const std::vector<KnownObject> known = {table("Near", 1.0, 1.0), table("Far", 5.0, 1.0)};
  OccupancyGrid g(0, 0, 0.25, 24, 8, CellState::kFree);
  for (const auto& k : known)
    for_cells_under(g, floor_box(k.position, k.box), [&](Cell c) { g.set(c, CellState::kOccupied); });
  return std::make_shared<const SearchMap>(std::move(g), known, rates);
}

Searcher searcher(std::vector<double> shares, SearcherOptions o = {}, DetectorRates rates = {0.7, 0.05, 1.5, false}) {
  return Searcher(two_tables(rates), std::make_unique<FixedPrior>(std::move(shares)), kTarget, "Apple", o);
}

const Pose kStart{{12, 1}, 2};  // the middle of the room, by the wall, facing +z

TEST(Searcher, WithEqualSharesTheNearestUnseenAreaComesFirst) {
  // From x = 1.6 m the near table is 0.6 m away, the far one 3.4 m.
  Searcher s = searcher({1, 1});
  const SearchDecision d = s.step({{6, 1}, 2}, {});
  EXPECT_EQ(d.phase, SearchPhase::kSearching);
  EXPECT_EQ(d.area, 0);
  ASSERT_TRUE(d.action.has_value());
}

TEST(Searcher, AStrongPriorSendsTheRobotToTheFarAreaAndNoPriorWeightDoesNot) {
  SearcherOptions full;
  full.prior_weight = 1;  // the shares weighed as they are (the default tempers them)
  Searcher strong = searcher({0.02, 0.98}, full);
  EXPECT_EQ(strong.step({{6, 1}, 2}, {}).area, 1);
  SearcherOptions o;
  o.prior_weight = 0;
  Searcher ignoring = searcher({0.02, 0.98}, o);
  EXPECT_EQ(ignoring.step({{6, 1}, 2}, {}).area, 0);
  EXPECT_EQ(ignoring.first_ranking().front().object, 1);  // the ranking is still the prior's
}

// From x = 1.6 m nearest-first takes the near table. A find of the apple on the far table in the
// home's memory sends the robot there; misses alone (the apple not seen at the near table) say
// nothing of where it is and change nothing.
TEST(Searcher, AFindInMemorySendsTheRobotThereAndMissesAloneChangeNothing) {
  const SceneGraph places = known_scene(two_tables()->known());
  const std::string near = place_key(places.object(0)), far = place_key(places.object(1));
  HomeMemory misses(1);
  for (double day = 0; day < 6; ++day) misses.add(MemoryRecord("Apple", near, day, MemoryKind::kMissed));
  Searcher a = searcher({1, 1});
  a.use_memory(misses, "Apple", 6);
  EXPECT_EQ(a.step({{6, 1}, 2}, {}).area, 0);
  HomeMemory found(1);
  found.add(MemoryRecord("Apple", far, 0, MemoryKind::kFound, Eigen::Vector3f(5.0f, 0.85f, 1.0f)));
  Searcher b = searcher({1, 1});
  b.use_memory(found, "Apple", 1);
  EXPECT_EQ(b.step({{6, 1}, 2}, {}).area, 1);
}

TEST(Searcher, VerifiesASightingBeforeSayingDone) {
  Searcher s = searcher({1, 1});
  // The robot 0.5 m from a detected apple on the near table's edge, facing it.
  const Pose at{{4, 2}, 0};  // centre (1.125, 0.625)
  Detection apple;
  apple.label = "Apple";
  apple.category = kTarget;
  apple.position = {1.125f + 0.5f, 0.85f, 0.625f};
  SearchDecision d = s.step(at, {apple});
  EXPECT_EQ(d.phase, SearchPhase::kVerifying) << "one sighting of a detector with false positives is not enough";
  ASSERT_TRUE(d.action.has_value());
  EXPECT_NE(*d.action, Action::kMoveAhead);
  EXPECT_GT(d.confidence, 0.5);
  EXPECT_LT(d.confidence, s.options().confirm_probability);
  // Looking again from where each action turns it: the place stays in view, seen every time.
  Pose p = at;
  int looks = 1;
  while (d.phase == SearchPhase::kVerifying && looks < 6) {
    p.heading = (p.heading + (*d.action == Action::kRotateLeft ? 1 : 7)) % 8;
    d = s.step(p, {apple});
    ++looks;
  }
  EXPECT_EQ(d.phase, SearchPhase::kFound);
  EXPECT_LE(looks, 4);
  EXPECT_FALSE(d.action.has_value());
  EXPECT_TRUE(s.found());
  EXPECT_GE(d.confidence, s.options().confirm_probability);
  // A clean detector confirms at once.
  Searcher clean = searcher({1, 1}, {}, {0.99, 0.001, 1.5, true});
  EXPECT_EQ(clean.step(at, {apple}).phase, SearchPhase::kFound);
}

TEST(Searcher, AFalseSightingIsDroppedAndTheSearchGoesOn) {
  Searcher s = searcher({1, 1});
  const Pose at{{4, 2}, 0};
  Detection ghost;
  ghost.label = "Apple";
  ghost.category = kTarget;
  ghost.position = {1.625f, 0.85f, 0.625f};
  EXPECT_EQ(s.step(at, {ghost}).phase, SearchPhase::kVerifying);
  SearchDecision d;
  Pose p = at;
  for (int k = 0; k < 6; ++k) {
    d = s.step(p, {});
    if (d.phase == SearchPhase::kSearching) break;
    ASSERT_TRUE(d.action.has_value());
    p.heading = (p.heading + (*d.action == Action::kRotateLeft ? 1 : 7)) % 8;
  }
  EXPECT_EQ(d.phase, SearchPhase::kSearching);
  EXPECT_TRUE(s.sightings().sightings().empty());
  EXPECT_FALSE(s.found());
}

TEST(Searcher, CountsTheBudgetFromThePoseChangesAndStopsAtIt) {
  SearcherOptions o;
  o.max_steps = 3;
  Searcher s = searcher({1, 1}, o);
  EXPECT_NE(s.step(kStart, {}).phase, SearchPhase::kOutOfSteps);
  s.step({{13, 1}, 2}, {});  // one move
  EXPECT_EQ(s.steps(), 1);
  const SearchDecision d = s.step({{13, 2}, 0}, {});  // one move and two turns
  EXPECT_EQ(s.steps(), 4);
  EXPECT_EQ(d.phase, SearchPhase::kOutOfSteps);
  EXPECT_FALSE(d.action.has_value());
  EXPECT_THROW(s.step({{99, 99}, 0}, {}), Error);
}

TEST(Searcher, BadOptionsAreRefusedByName) {
  auto message = [](SearcherOptions o) {
    try {
      searcher({1, 1}, o);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  SearcherOptions o;
  o.look_cost = 0;
  EXPECT_NE(message(o).find("look_cost"), std::string::npos);
  o = {};
  o.confirm_probability = 1;
  EXPECT_NE(message(o).find("confirm_probability"), std::string::npos);
  o = {};
  o.max_steps = 0;
  EXPECT_NE(message(o).find("max_steps"), std::string::npos);
  o = {};
  o.prior_weight = -1;
  EXPECT_NE(message(o).find("prior_weight"), std::string::npos);
}

}  // namespace
}  // namespace gnnav::runtime
