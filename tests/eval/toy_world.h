#pragma once
// Small hand-made floorplans for the simulator's and the agents' tests.
#include <array>
#include <string>
#include <vector>

#include "gnnav/runtime/occupancy_grid.h"
#include "gnnav/sim/search_world.h"

namespace gnnav::eval::toy {

// A 0.25 m lattice of reachable points: columns 0..w-1 at x = 0.25 c, rows 0..h-1 at z = 0.25 r,
// with `margin` cells of non-free border around it.
inline runtime::OccupancyGrid room(int w, int h, int margin = 2) {
  std::vector<std::array<double, 2>> xz;
  for (int r = 0; r < h; ++r)
    for (int c = 0; c < w; ++c) xz.push_back({0.25 * c, 0.25 * r});
  return runtime::from_reachable_positions(xz, 0.25, margin);
}

// An object standing on the floor at (x, z), `height` tall; lower than 0.3 m it is pickupable.
inline sim::ThorObject object(const std::string& id, const std::string& type, double x, double z, double height,
                              double size = 0.2) {
  sim::ThorObject o;
  o.id = id;
  o.type = type;
  o.position = {static_cast<float>(x), static_cast<float>(height / 2), static_cast<float>(z)};
  o.box_center = o.position;
  o.box_size = {static_cast<float>(size), static_cast<float>(height), static_cast<float>(size)};
  o.pickupable = height < 0.3;
  return o;
}

// A piece of furniture or a fixture (not pickupable) standing at (x, z), `height` tall.
inline sim::ThorObject fixture(const std::string& id, const std::string& type, double x, double z,
                               double height = 0.9) {
  sim::ThorObject o = object(id, type, x, z, height);
  o.pickupable = false;
  return o;
}

// The grid cell of world (x, z).
inline runtime::Cell at(const sim::SearchWorld& w, double x, double z) { return w.grid().world_to_cell(x, z); }

}  // namespace gnnav::eval::toy
