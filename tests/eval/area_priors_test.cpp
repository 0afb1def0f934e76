// The area orderings' score tables: the support prior (vg-support) from a hand-made triplet
// table, and the ordering that follows it on a toy floorplan.
#include <gtest/gtest.h>

#include <set>

#include "gnnav/common/error.h"
#include "gnnav/eval/area_priors.h"
#include "gnnav/sim/known_map.h"
#include "toy_world.h"

namespace gnnav::eval {
namespace {

// What every prior of these tests reads: the world, its known objects for a knife, the categories.
PriorInputs knife_inputs(const sim::SearchWorld& world, const sim::CategoryOf& categories) {
  PriorInputs in;
  in.world = &world;
  in.known = sim::known_objects(world.scene(), "Knife", categories);
  in.target = "Knife";
  in.categories = &categories;
  return in;
}

constexpr const char* kTriplets =
    "subject\tpredicate\tobject\tcount\n"
    "cup\ton\tcounter\t10\n"
    "book\ton\tshelf\t20\n"
    "vase\ton top of\tshelf\t10\n"
    "man\tnear\tcounter\t100\n"  // near places, it does not hold: not counted
    "plate\tin\tcabinet\t5\n"
    "counter\tnear\tfridge\t7\n";

TEST(VgSupport, CountsWhatRestsOnOrInEachFixedTypeWhateverTheTarget) {
  const auto table = dataset::parse_count_table(kTriplets, "t.tsv");
  std::map<std::string, std::string> matches;
  const TypeScores s = TypeScores::vg_support(table, {"CounterTop", "Shelf", "Cabinet", "Fridge"}, nullptr, &matches);
  for (const char* target : {"Knife", "Book"}) {
    EXPECT_EQ(s.get(target, "Shelf"), 30);
    EXPECT_EQ(s.get(target, "CounterTop"), 10);
    EXPECT_EQ(s.get(target, "Cabinet"), 5);
    EXPECT_EQ(s.get(target, "Fridge"), 0);
  }
  EXPECT_EQ(matches["CounterTop"], "counter (surface)");
  EXPECT_EQ(matches["Shelf"], "shelf (exact)");
  EXPECT_EQ(matches["Fridge"], "(none)") << "the fridge holds nothing in this table";
}

TEST(VgSupport, APairTableWithoutPredicatesIsRefused) {
  const auto pairs = dataset::parse_count_table("a\tb\tcount\ncup\tcounter\t3\n", "pairs.tsv");
  EXPECT_THROW(TypeScores::vg_support(pairs, {"CounterTop"}), Error);
}

TEST(VgSupport, ThePriorRanksTheBiggestSupportFirst) {
  sim::ThorScene scene;
  scene.name = "FloorPlan1";
  auto fixed = [](const std::string& id, const std::string& type, double x) { return toy::fixture(id, type, x, 0.5); };
  scene.objects = {fixed("Cabinet|1", "Cabinet", 0.25), fixed("CounterTop|1", "CounterTop", 0.5),
                   fixed("Shelf|1", "Shelf", 1.0), toy::object("Knife|1", "Knife", 1.0, 0.75, 0.05)};
  const sim::SearchWorld world(scene, toy::room(8, 8));
  const auto table = dataset::parse_count_table(kTriplets, "t.tsv");
  const TypeScores support = TypeScores::vg_support(table, {"Cabinet", "CounterTop", "Shelf", "Knife"});
  const sim::CategoryOf categories;
  PriorInputs in = knife_inputs(world, categories);
  in.vg_support = &support;
  auto prior = make_area_prior("vg-support", in);
  std::vector<std::string> order;
  for (const auto& r : prior->rank())
    order.push_back(scene.objects[static_cast<size_t>(in.known[static_cast<size_t>(r.object)])].type);
  EXPECT_EQ(order, (std::vector<std::string>{"Shelf", "CounterTop", "Cabinet"}));
  EXPECT_GT(prior->rank()[0].share, prior->rank()[1].share);
  in.vg_support = nullptr;
  EXPECT_THROW(make_area_prior("vg-support", in), Error);
}

// The reference ceiling reads the answer: the furniture holding a visible knife comes first;
// a knife inside the closed cabinet is not visible and does not count.
TEST(Truth, RanksTheFurnitureThatHoldsAVisibleTargetFirst) {
  sim::ThorScene scene;
  scene.name = "FloorPlan1";
  auto fixed = [](const std::string& id, const std::string& type, double x) { return toy::fixture(id, type, x, 0.5); };
  sim::ThorObject cabinet = fixed("Cabinet|1", "Cabinet", 0.25);
  cabinet.openable = true;  // and closed
  sim::ThorObject sofa = fixed("Sofa|1", "Sofa", 1.5);
  sofa.moveable = true;  // pushable furniture is part of the known map
  sim::ThorObject in_cabinet = toy::object("Knife|1", "Knife", 0.25, 0.5, 0.05);
  in_cabinet.parents = {"Cabinet|1"};
  sim::ThorObject on_shelf = toy::object("Knife|2", "Knife", 1.0, 0.75, 0.05);
  on_shelf.parents = {"Shelf|1"};
  scene.objects = {cabinet,  fixed("CounterTop|1", "CounterTop", 0.5), in_cabinet,
                   on_shelf, fixed("Shelf|1", "Shelf", 1.0),           sofa};
  for (auto& o : scene.objects)
    if (!o.parents.empty()) o.parent = scene.find(o.parents.front());
  const sim::SearchWorld world(scene, toy::room(8, 8));
  ASSERT_TRUE(world.hidden(2));
  const sim::CategoryOf categories;
  PriorInputs in;
  in.world = &world;
  in.known = sim::known_objects(scene, "Knife", categories);
  ASSERT_EQ(in.known, (std::vector<int>{0, 1, 4, 5}));
  in.target = "Knife";
  in.categories = &categories;
  for (uint64_t seed = 0; seed < 5; ++seed) {
    in.seed = seed;
    auto prior = make_area_prior("truth", in);
    const auto& first = prior->rank().front();
    EXPECT_EQ(scene.objects[static_cast<size_t>(in.known[static_cast<size_t>(first.object)])].type, "Shelf");
    EXPECT_GT(first.share, 0.5);  // the holder against three empty places at the 1% floor
  }
}

// The in-domain target-blind reference: the furniture anything sits on most often comes first,
// whatever the target, from the oracle's own table summed over targets.
TEST(Popular, RanksByWhatSitsOnEachTypeWhateverTheTarget) {
  sim::ThorScene scene;
  scene.name = "FloorPlan1";
  auto fixed = [](const std::string& id, const std::string& type, double x) { return toy::fixture(id, type, x, 0.5); };
  scene.objects = {fixed("Shelf|1", "Shelf", 0.25), fixed("CounterTop|1", "CounterTop", 1.0),
                   fixed("Cabinet|1", "Cabinet", 1.75)};
  const sim::SearchWorld world(scene, toy::room(8, 8));
  TypeScores table;
  table.add("Apple", "CounterTop", 3);
  table.add("Mug", "CounterTop", 4);
  table.add("Knife", "Shelf", 5);  // the knife's own holder is the shelf, but the counter holds more
  EXPECT_EQ(table.total("CounterTop"), 7);
  EXPECT_EQ(table.total("Sofa"), 0);
  const sim::CategoryOf categories;
  PriorInputs in = knife_inputs(world, categories);
  EXPECT_THROW(make_area_prior("popular", in), Error);
  in.in_domain = &table;
  for (const char* target : {"Knife", "Book"}) {
    in.target = target;
    EXPECT_EQ(scene.objects[static_cast<size_t>(make_area_prior("popular", in)->rank().front().object)].type,
              "CounterTop");
  }
  in.target = "Knife";
  EXPECT_EQ(scene.objects[static_cast<size_t>(make_area_prior("oracle", in)->rank().front().object)].type, "Shelf");
}

// The room reference reads the answer's room: in a home, every known object of the room that
// holds the visible knife comes before any of the other room's, in a random order within it.
TEST(RoomFirst, RanksTheTargetsRoomFirstInARandomOrder) {
  sim::ThorScene scene;
  scene.name = "Home1";
  auto fixed = [](const std::string& id, const std::string& type, double x, double z) {
    return toy::fixture(id, type, x, z);
  };
  sim::ThorObject knife = toy::object("Knife|1", "Knife", 1.75, 0.25, 0.05);
  knife.parents = {"Shelf|1"};
  scene.objects = {fixed("CounterTop|1", "CounterTop", 0.25, 0.25), fixed("Cabinet|1", "Cabinet", 0.25, 1.25),
                   fixed("Shelf|1", "Shelf", 1.75, 0.25),           fixed("Sink|1", "Sink", 1.75, 1.25),
                   fixed("Toilet|1", "Toilet", 1.25, 1.5),          knife};
  scene.objects.back().parent = scene.find("Shelf|1");
  const auto grid = toy::room(8, 8);
  sim::WorldRooms rooms;
  rooms.types = {"kitchen", "bathroom"};
  rooms.of_object = {0, 0, 1, 1, 1, 1};
  rooms.of_cell.assign(static_cast<size_t>(grid.width()) * static_cast<size_t>(grid.height()), -1);
  rooms.walls.assign(rooms.of_cell.size(), 0);
  const sim::SearchWorld world(scene, grid, {}, rooms);
  const sim::CategoryOf categories;
  PriorInputs in;
  in.world = &world;
  in.known = sim::known_objects(scene, "Knife", categories);
  ASSERT_EQ(in.known.size(), 5u);
  in.target = "Knife";
  in.categories = &categories;
  std::set<std::vector<int>> orders;
  for (uint64_t seed = 0; seed < 8; ++seed) {
    in.seed = seed;
    auto prior = make_area_prior("room-first", in);
    std::vector<int> order;
    for (const auto& r : prior->rank()) order.push_back(r.object);
    for (size_t i = 0; i < 3; ++i) EXPECT_GE(order[i], 2) << "seed " << seed;  // the bathroom's three first
    EXPECT_GT(prior->rank()[2].share, 0.0);
    orders.insert({order.begin(), order.begin() + 3});
  }
  EXPECT_GT(orders.size(), 1u);  // random within the room
  EXPECT_FALSE(searcher_options_for("room-first", {}).weigh_drive);
}

}  // namespace
}  // namespace gnnav::eval
