// The searcher's map: where a target may lie on each piece of furniture (the top of a low one,
// the faces of a tall one), what blocks the camera, and the viewpoints that see each area.
#include <gtest/gtest.h>

#include <algorithm>

#include "gnnav/common/error.h"
#include "gnnav/runtime/search_map.h"

namespace gnnav::runtime {
namespace {

KnownObject furniture(const std::string& label, float x, float z, float sx, float sz, float height) {
  KnownObject k;
  k.label = label;
  k.position = {x, height / 2, z};
  k.box = Box3{{x - sx / 2, 0, z - sz / 2}, {x + sx / 2, height, z + sz / 2}};
  return k;
}

// A 5 x 3 m room at 0.25 m, free but where the furniture stands.
OccupancyGrid room_without(const std::vector<KnownObject>& known) {
  OccupancyGrid g(0, 0, 0.25, 20, 12, CellState::kFree);
  for (const auto& k : known)
    for_cells_under(g, floor_box(k.position, k.box), [&](Cell c) { g.set(c, CellState::kOccupied); });
  return g;
}

TEST(SearchMap, LowFurnitureIsSearchedOnItsTopAndTallFurnitureOnItsFaces) {
  const std::vector<KnownObject> known = {furniture("CounterTop", 1.0, 1.5, 1.0, 0.5, 0.9),
                                          furniture("ShelvingUnit", 4.0, 1.5, 0.5, 1.0, 1.8),
                                          furniture("StoveKnob", 2.5, 0.3, 0.05, 0.05, 0.05)};
  const SearchMap map(room_without(known), known, {0.7, 0.05, 1.8, false});
  ASSERT_EQ(map.areas().size(), 3u);
  EXPECT_EQ(map.areas()[0].points.size(), 8u);  // 4 x 2 cells under the counter's top
  EXPECT_EQ(map.areas()[1].points.size(), 8u);  // 2 x 4 cells, all on the edge of the shelving's footprint
  EXPECT_EQ(map.areas()[2].points.size(), 1u);  // smaller than a cell: its centre
  EXPECT_TRUE(map.view().blocks_sight(map.grid().world_to_cell(4.0, 1.5)));  // the tall one blocks the camera
  EXPECT_FALSE(map.view().blocks_sight(map.grid().world_to_cell(1.0, 1.5)));
  // 20 x 12 cells, 0.0625 m^2 each.
  EXPECT_NEAR(map.searchable_area_m2(), 240 * 0.0625, 1e-9);
}

TEST(SearchMap, ViewpointsSeeTheAreaWithinRangeAndNotThroughTallFurniture) {
  // The counter at x = 1 m, a wall of shelving between it and the room's far end.
  const std::vector<KnownObject> known = {furniture("CounterTop", 1.0, 1.5, 0.5, 0.5, 0.9),
                                          furniture("ShelvingUnit", 2.5, 1.5, 0.25, 3.0, 1.8)};
  const SearchMap map(room_without(known), known, {0.7, 0.05, 1.0, false}, SearchMapOptions{1.5, 90, 0.5, 24});
  const auto& views = map.areas()[0].viewpoints;
  ASSERT_FALSE(views.empty());
  for (const auto& v : views) {
    const auto c = map.grid().cell_center(v.pose.cell);
    EXPECT_LT(c[0], 2.5) << "a viewpoint behind the shelving";
    EXPECT_TRUE(map.grid().free(v.pose.cell));
    for (size_t k = 0; k < v.points.size(); ++k) {
      const auto& p = map.areas()[0].points[v.points[k]];
      EXPECT_TRUE(map.view().in_view(v.pose, p, 1.5));
      EXPECT_GT(v.chance[k], 0.0f);
    }
  }
  SearchMapOptions bad;
  bad.max_surface_points = 0;
  try {
    const SearchMap m(room_without(known), known, {}, bad);
    FAIL();
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("max_surface_points"), std::string::npos);
  }
}

}  // namespace
}  // namespace gnnav::runtime
