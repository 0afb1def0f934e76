#include "gnnav/sim/home_world.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>

#include "gnnav/common/error.h"
#include "gnnav/sim/floorplans.h"
#include "gnnav/sim/thor_links.h"

namespace gnnav::sim {
namespace {

constexpr double kCell_m = 0.25;  // AI2-THOR's reachable grid

int cell_index(double metres) { return static_cast<int>(std::lround(metres / kCell_m)); }

// A room as read, in its own cells: the reachable ones, and the cells under furniture that
// stands on the floor (a door may not cross them).
struct RoomCells {
  ThorScene scene;
  std::string reachable_file;
  std::vector<std::array<int, 2>> reachable;
  std::vector<std::array<int, 4>> furniture;  // column and row ranges under low, floor-standing boxes
  std::array<int, 4> extent{};                // first column, last column, first row, last row
  std::array<int, 2> door{};                  // the door's first cell
  int orientation = 0;                        // kOrientations' index
};

// The room turned so that another wall faces the corridor: transposed (x and z swapped), then
// mirrored north-south. Mirror images are rooms too; the cells stay on the 0.25 m lattice.
struct Orientation {
  bool transpose = false, mirror = false;
  const char* name;
};
constexpr Orientation kOrientations[] = {{false, false, "as is"},
                                         {false, true, "mirrored"},
                                         {true, false, "transposed"},
                                         {true, true, "transposed, mirrored"}};

Eigen::Vector3f oriented(const Eigen::Vector3f& v, const Orientation& t, bool size) {
  Eigen::Vector3f out = t.transpose ? Eigen::Vector3f(v.z(), v.y(), v.x()) : v;
  if (t.mirror && !size) out.z() = -out.z();
  return out;
}

ThorScene oriented(ThorScene s, const Orientation& t) {
  for (auto& o : s.objects) {
    o.position = oriented(o.position, t, false);
    o.box_center = oriented(o.box_center, t, false);
    o.box_size = oriented(o.box_size, t, true);
  }
  return s;
}

// The cells whose centres (at whole multiples of 0.25 m) lie in the box's footprint, as
// runtime::for_cells_under counts them; a box narrower than a cell may hold none (first > last).
std::array<int, 4> box_cells(const ThorObject& o) {
  const double hx = o.box_size.x() / 2, hz = o.box_size.z() / 2;
  return {static_cast<int>(std::ceil((o.box_center.x() - hx) / kCell_m)),
          static_cast<int>(std::floor((o.box_center.x() + hx) / kCell_m)),
          static_cast<int>(std::ceil((o.box_center.z() - hz) / kCell_m)),
          static_cast<int>(std::floor((o.box_center.z() + hz) / kCell_m))};
}

void grow(std::array<int, 4>& e, int col, int row) {
  e = {std::min(e[0], col), std::max(e[1], col), std::min(e[2], row), std::max(e[3], row)};
}

std::vector<std::array<int, 2>> reachable_cells(const std::filesystem::path& file) {
  const runtime::OccupancyGrid g = runtime::load_thor_reachable(file);
  if (std::abs(g.resolution() - kCell_m) > 1e-9)
    throw Error(file.string() + ": expected grid_size 0.25 (a home is laid out on AI2-THOR's 0.25 m grid)");
  std::vector<std::array<int, 2>> out;
  for (int r = 0; r < g.height(); ++r)
    for (int c = 0; c < g.width(); ++c)
      if (g.free({c, r})) {
        const auto p = g.cell_center({c, r});
        out.push_back({cell_index(p[0]), cell_index(p[1])});
      }
  return out;
}

RoomCells measure_room(ThorScene scene, const std::vector<std::array<int, 2>>& reachable, const std::string& file) {
  RoomCells r;
  r.scene = std::move(scene);
  r.reachable_file = file;
  r.reachable = reachable;
  r.extent = {std::numeric_limits<int>::max(), std::numeric_limits<int>::min(), std::numeric_limits<int>::max(),
              std::numeric_limits<int>::min()};
  for (const auto& [c, row] : r.reachable) grow(r.extent, c, row);
  for (const auto& o : r.scene.objects) {
    if (o.type == "Floor") continue;  // structure: its box is the whole room
    const auto b = box_cells(o);
    if (b[0] > b[1] || b[2] > b[3]) {  // too small to cover a cell centre: its centre's cell
      grow(r.extent, cell_index(o.position.x()), cell_index(o.position.z()));
      continue;
    }
    grow(r.extent, b[0], b[2]);
    grow(r.extent, b[1], b[3]);
    const double bottom = o.box_center.y() - o.box_size.y() / 2;
    if (!o.pickupable && bottom < SearchWorld::kFloorClearance_m) r.furniture.push_back(b);
  }
  r.extent = {r.extent[0] - 1, r.extent[1] + 1, r.extent[2] - 1, r.extent[3] + 1};  // the margin
  return r;
}

std::optional<std::array<int, 2>> find_door(const RoomCells& r, bool north);

// The room in the first orientation whose corridor side has a door.
RoomCells read_room(const std::filesystem::path& data, int floorplan, bool north) {
  const ThorScene scene = load_floorplan(data, floorplan);
  const std::string file = (data / "reachable" / (scene.name + ".json")).string();
  const auto reachable = reachable_cells(file);
  for (int k = 0; k < 4; ++k) {
    const Orientation& t = kOrientations[k];
    std::vector<std::array<int, 2>> cells;
    for (const auto& [c, row] : reachable) {
      std::array<int, 2> p = t.transpose ? std::array<int, 2>{row, c} : std::array<int, 2>{c, row};
      if (t.mirror) p[1] = -p[1];
      cells.push_back(p);
    }
    RoomCells r = measure_room(oriented(scene, t), cells, file);
    if (const auto door = find_door(r, north)) {
      r.door = *door;
      r.orientation = k;
      return r;
    }
  }
  // Furniture over every way out (FloorPlan419's BathtubBasin box covers its whole floor, so its
  // own world has no free cell either): the nearest cell as the room is, whatever stands there.
  RoomCells r = measure_room(scene, reachable, file);
  auto way = r;
  way.furniture.clear();
  r.door = *find_door(way, north);
  return r;
}

// Where the rule puts each room: its shift in cells, from its extent.
std::array<std::array<int, 2>, 4> place_rooms(const std::array<RoomCells, 4>& rooms, int corridor) {
  std::array<std::array<int, 2>, 4> shift{};
  for (int row = 0; row < 2; ++row) {  // north: kitchen, living room; south: bedroom, bathroom
    int next_col = 0;
    for (int k = 0; k < 2; ++k) {
      const int i = 2 * row + k;
      const auto& e = rooms[static_cast<size_t>(i)].extent;
      const int dc = next_col - e[0];
      const int dr = row == 0 ? corridor + 1 - e[2] : -2 - e[3];
      shift[static_cast<size_t>(i)] = {dc, dr};
      next_col = e[1] + dc + 2;  // one wall column between
    }
  }
  return shift;
}

bool crosses_furniture(const RoomCells& r, int col, int row) {
  for (const auto& b : r.furniture)
    if (col >= b[0] && col <= b[1] && row >= b[2] && row <= b[3]) return true;
  return false;
}

// The door's first cell, in the room's own cells: the reachable cell nearest the corridor whose
// straight run to the room's edge on that side crosses no furniture.
std::optional<std::array<int, 2>> find_door(const RoomCells& r, bool north) {
  std::vector<std::array<int, 2>> cells = r.reachable;
  const int mid2 = r.extent[0] + r.extent[1];  // twice the middle column
  std::sort(cells.begin(), cells.end(), [&](const auto& a, const auto& b) {
    const int da = north ? a[1] : -a[1], db = north ? b[1] : -b[1];
    if (da != db) return da < db;
    return std::abs(2 * a[0] - mid2) < std::abs(2 * b[0] - mid2);
  });
  for (const auto& c : cells) {
    bool clear = true;
    for (int row = c[1] + (north ? -1 : 1); clear && (north ? row >= r.extent[2] : row <= r.extent[3]);
         row += north ? -1 : 1)
      clear = !crosses_furniture(r, c[0], row);
    if (clear) return c;
  }
  return std::nullopt;
}

// The home's objects: every room's, ids prefixed by the floorplan, positions shifted.
ThorScene home_scene(const std::string& name, const std::array<const ThorScene*, 4>& rooms,
                     const std::array<std::array<int, 2>, 4>& shift, std::vector<std::string>& room_of_id) {
  ThorScene s;
  s.name = name;
  for (size_t i = 0; i < rooms.size(); ++i) {
    const Eigen::Vector3f d(static_cast<float>(shift[i][0] * kCell_m), 0, static_cast<float>(shift[i][1] * kCell_m));
    const std::string prefix = rooms[i]->name + "/";
    for (ThorObject o : rooms[i]->objects) {
      o.id = prefix + o.id;
      for (auto& p : o.parents) p = prefix + p;
      o.position += d;
      o.box_center += d;
      o.parent = -1;
      s.objects.push_back(std::move(o));
      room_of_id.push_back(rooms[i]->name);
    }
  }
  std::vector<size_t> order(s.objects.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) { return s.objects[a].id < s.objects[b].id; });
  ThorScene sorted{s.name, {}};
  std::vector<std::string> rooms_sorted;
  for (size_t i : order) {
    sorted.objects.push_back(std::move(s.objects[i]));
    rooms_sorted.push_back(room_of_id[i]);
  }
  room_of_id = std::move(rooms_sorted);
  for (auto& o : sorted.objects)
    for (const auto& p : o.parents)
      if (const int i = sorted.find(p); i >= 0) {
        o.parent = i;
        break;
      }
  return sorted;
}

// The home's cells: bounds (first column, first row, width, height) over every room's extent
// and the corridor, one wall cell around.
std::array<int, 4> home_bounds(const std::array<RoomCells, 4>& rooms, const std::array<std::array<int, 2>, 4>& shift,
                               int corridor) {
  std::array<int, 4> e = {0, 0, 0, corridor - 1};
  for (size_t i = 0; i < rooms.size(); ++i) {
    const auto& x = rooms[i].extent;
    grow(e, x[0] + shift[i][0], x[2] + shift[i][1]);
    grow(e, x[1] + shift[i][0], x[3] + shift[i][1]);
  }
  return {e[0] - 1, e[2] - 1, e[1] - e[0] + 3, e[3] - e[2] + 3};
}

// Each object's room index, from the floorplan it came from.
std::vector<int> object_rooms(const std::vector<HomeRoom>& rooms, const std::vector<std::string>& room_of_id) {
  std::vector<int> out;
  for (const auto& name : room_of_id) {
    int k = 0;
    while (rooms[static_cast<size_t>(k)].floorplan != name) ++k;
    out.push_back(k);
  }
  return out;
}

}  // namespace

Eigen::Vector3f home_position(const HomeRoom& room, const Eigen::Vector3f& in_room) {
  const Orientation& t = kOrientations[room.orientation & 3];
  return oriented(in_room, t, false) +
         Eigen::Vector3f(static_cast<float>(room.shift[0] * kCell_m), 0, static_cast<float>(room.shift[1] * kCell_m));
}

HomeSet parse_home_set(const std::string& set) {
  HomeSet s;
  std::string range = set;
  if (range.rfind("cos", 0) == 0) {
    range = range.substr(3);
  } else if (range.rfind("all", 0) == 0) {
    s.cos_targets = false;
    range = range.substr(3);
  }
  try {
    for (int n : floorplan_range(range))
      if (n <= 30) s.homes.push_back(n);  // the kitchens' numbers are the homes'
  } catch (const Error&) {
    throw Error("home set \"" + set + "\": expected [cos|all]LO-HI with 1 <= LO <= HI <= 30, e.g. cos21-30");
  }
  return s;
}

std::array<int, 4> home_floorplans(int number) { return {number, 200 + number, 300 + number, 400 + number}; }

Home load_home(const std::filesystem::path& data, int number, const HomeOptions& options) {
  if (number < 1 || number > 30) throw Error("home " + std::to_string(number) + ": expected a home from 1 to 30");
  if (options.corridor_cells < 2) throw Error("home options: the corridor needs at least 2 cells");
  const auto plans = home_floorplans(number);
  std::array<RoomCells, 4> rooms;
  for (size_t i = 0; i < 4; ++i) rooms[i] = read_room(data, plans[i], i < 2);
  const int corridor = options.corridor_cells;
  const auto shift = place_rooms(rooms, corridor);

  Home h;
  h.name = "Home" + std::to_string(number);
  std::vector<std::string> room_of_id;
  h.scene = home_scene(h.name, {&rooms[0].scene, &rooms[1].scene, &rooms[2].scene, &rooms[3].scene}, shift, room_of_id);
  const auto b = home_bounds(rooms, shift, corridor);
  h.reachable = runtime::OccupancyGrid((b[0] - 0.5) * kCell_m, (b[1] - 0.5) * kCell_m, kCell_m, b[2], b[3],
                                       runtime::CellState::kOccupied);
  const size_t cells = static_cast<size_t>(b[2]) * static_cast<size_t>(b[3]);
  h.layout.of_cell.assign(cells, -1);
  h.layout.walls.assign(cells, 1);
  auto at = [&](int col, int row) {
    return static_cast<size_t>(row - b[1]) * static_cast<size_t>(b[2]) + static_cast<size_t>(col - b[0]);
  };
  auto open = [&](int col, int row) {
    h.reachable.set({col - b[0], row - b[1]}, runtime::CellState::kFree);
    h.layout.walls[at(col, row)] = 0;
  };
  for (int row = 0; row < corridor; ++row)
    for (int col = b[0] + 1; col < b[0] + b[2] - 1; ++col) open(col, row);
  for (size_t i = 0; i < 4; ++i) {
    const bool north = i < 2;
    const auto& r = rooms[i];
    const int dc = shift[i][0], dr = shift[i][1];
    HomeRoom room{r.scene.name,
                  room_type_of(r.scene.name),
                  r.orientation,
                  shift[i],
                  {r.extent[0] + dc - b[0], r.extent[1] + dc - b[0], r.extent[2] + dr - b[1], r.extent[3] + dr - b[1]},
                  {}};
    h.layout.types.push_back(room.room_type);
    for (int row = r.extent[2] + dr; row <= r.extent[3] + dr; ++row)
      for (int col = r.extent[0] + dc; col <= r.extent[1] + dc; ++col) {
        h.layout.walls[at(col, row)] = 0;
        h.layout.of_cell[at(col, row)] = static_cast<int>(i);
      }
    for (const auto& [c, row] : r.reachable) open(c + dc, row + dr);
    const auto door = r.door;
    room.door = {door[0] + dc - b[0], door[1] + dr - b[1]};
    // The run from the door cell to the corridor: the room's margin and the wall row.
    for (int row = door[1] + dr + (north ? -1 : 1); north ? row >= corridor : row < 0; row += north ? -1 : 1)
      open(door[0] + dc, row);
    h.rooms.push_back(room);
  }
  h.layout.of_object = object_rooms(h.rooms, room_of_id);
  return h;
}

Home rearranged_home(const Home& home, const std::array<ThorScene, 4>& layouts) {
  if (home.rooms.size() != 4) throw Error(home.name + ": a home has four rooms");
  std::array<ThorScene, 4> turned;
  std::array<std::array<int, 2>, 4> shift{};
  for (size_t i = 0; i < 4; ++i) {
    if (layouts[i].name != home.rooms[i].floorplan)
      throw Error(home.name + ": expected a layout of " + home.rooms[i].floorplan + " for its " +
                  home.rooms[i].room_type + ", got " + layouts[i].name);
    turned[i] = oriented(layouts[i], kOrientations[home.rooms[i].orientation & 3]);
    shift[i] = home.rooms[i].shift;
  }
  Home h = home;
  std::vector<std::string> room_of_id;
  h.scene = home_scene(home.name, {&turned[0], &turned[1], &turned[2], &turned[3]}, shift, room_of_id);
  h.layout.of_object = object_rooms(h.rooms, room_of_id);
  return h;
}

SearchWorld make_home_world(const Home& home, SearchWorldOptions options) {
  return SearchWorld(home.scene, home.reachable, options, home.layout);
}

}  // namespace gnnav::sim
