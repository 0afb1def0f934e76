// The AI2-THOR link ground truth on hand-made floorplans whose answer is known.
#include "gnnav/sim/thor_links.h"

#include <gtest/gtest.h>

namespace gnnav::eval {
namespace {

sim::ThorObject object(const std::string& id, const std::string& type, float x, float z,
                       std::vector<std::string> parents = {}) {
  sim::ThorObject o;
  o.id = id;
  o.type = type;
  o.position = {x, 0.9f, z};
  o.parents = std::move(parents);
  return o;
}

int32_t index(const sim::ThorLinkTruth& t, const std::string& type) {
  for (size_t i = 0; i < t.categories.size(); ++i)
    if (t.categories[i] == type) return static_cast<int32_t>(i);
  return -1;
}

TEST(RoomType, FollowsTheFloorplanNumbering) {
  EXPECT_EQ(sim::room_type_of("FloorPlan1"), "kitchen");
  EXPECT_EQ(sim::room_type_of("FloorPlan30"), "kitchen");
  EXPECT_EQ(sim::room_type_of("FloorPlan201"), "living_room");
  EXPECT_EQ(sim::room_type_of("FloorPlan330"), "bedroom");
  EXPECT_EQ(sim::room_type_of("FloorPlan430_physics"), "bathroom");
  EXPECT_EQ(sim::room_type_of("FloorPlan31"), "");
  EXPECT_EQ(sim::room_type_of("FloorPlan"), "");
  EXPECT_EQ(sim::room_type_of("FloorPlan5x"), "");
  EXPECT_EQ(sim::room_type_of("Kitchen1"), "");
}

TEST(ThorLinks, NearnessAndReceptaclesLinkStructureIsDroppedSelfPairsAreNot) {
  sim::ThorScene kitchen;
  kitchen.name = "FloorPlan5";
  kitchen.objects = {
      object("Knife|1", "Knife", 0, 0),       object("CounterTop|1", "CounterTop", 0.6f, 0.5f),  // 0.78 m: near
      object("Fridge|1", "Fridge", 4, 0),     object("Egg|1", "Egg", 5.5f, 0, {"Fridge|1"}),     // 1.5 m, inside
      object("Knife|2", "Knife", 0.2f, 0),     // another knife: no Knife-Knife link
      object("Floor|1", "Floor", 0.1f, 0.1f),  // structure
      object("Apple|1", "Apple", 2.0f, 0)};    // 1.4 m from the countertop: alone
  sim::ThorScene bedroom;
  bedroom.name = "FloorPlan301";
  bedroom.objects = {object("Bed|1", "Bed", 0, 0), object("Apple|2", "Apple", 0.5f, 0)};
  const sim::ThorLinkTruth t = sim::thor_link_truth({kitchen, bedroom});
  EXPECT_EQ(t.scenes, 2);
  EXPECT_EQ(t.dropped, std::vector<std::string>{"Floor"});
  EXPECT_EQ(index(t, "Floor"), -1);
  ASSERT_EQ(t.categories.size(), 6u);  // Apple Bed CounterTop Egg Fridge Knife
  const int32_t knife = index(t, "Knife"), counter = index(t, "CounterTop"), fridge = index(t, "Fridge"),
                egg = index(t, "Egg"), apple = index(t, "Apple"), bed = index(t, "Bed");
  EXPECT_TRUE(t.is_linked(knife, counter));
  EXPECT_TRUE(t.is_linked(counter, knife));
  EXPECT_TRUE(t.is_linked(egg, fridge));  // by the receptacle relation, not the distance
  EXPECT_FALSE(t.is_linked(knife, knife));
  EXPECT_FALSE(t.is_linked(apple, counter));
  EXPECT_FALSE(t.is_linked(knife, fridge));
  EXPECT_TRUE(t.is_linked(apple, bed));  // in the bedroom
  EXPECT_EQ(t.linked.size(), 3u);
  // Per room type: the bedroom's link is not the kitchen's, and presence is per room.
  EXPECT_TRUE(t.is_linked_in("bedroom", apple, bed));
  EXPECT_FALSE(t.is_linked_in("kitchen", apple, bed));
  EXPECT_TRUE(t.is_linked_in("kitchen", knife, counter));
  EXPECT_EQ(t.present.at("bedroom"), (std::vector<int32_t>{apple, bed}));
  EXPECT_EQ(t.present.at("kitchen").size(), 5u);
  EXPECT_EQ(t.present.count("bathroom"), 0u);
}

TEST(ThorLinks, TheDistanceIsConfigurable) {
  sim::ThorScene s;
  s.name = "FloorPlan401";
  s.objects = {object("Toilet|1", "Toilet", 0, 0), object("SoapBar|1", "SoapBar", 1.5f, 0)};
  EXPECT_TRUE(sim::thor_link_truth({s}).linked.empty());
  sim::ThorLinkOptions o;
  o.distance_m = 2.0;
  EXPECT_EQ(sim::thor_link_truth({s}, o).linked.size(), 1u);
}

}  // namespace
}  // namespace gnnav::eval
