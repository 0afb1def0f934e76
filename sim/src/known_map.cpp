#include "gnnav/sim/known_map.h"

#include <algorithm>

#include "gnnav/sim/search_world.h"
#include "gnnav/sim/thor_links.h"

namespace gnnav::sim {
namespace {

int32_t category_of(const std::string& type, const CategoryOf& categories) {
  const auto it = categories.find(type);
  return it == categories.end() ? -1 : it->second;
}

}  // namespace

bool reveals_target(const ThorObject& o, const std::string& target, const CategoryOf& categories) {
  if (o.type == target) return true;
  const int32_t t = category_of(target, categories);
  return t >= 0 && category_of(o.type, categories) == t;
}

std::vector<int> known_objects(const ThorScene& scene, const std::string& target, const CategoryOf& categories) {
  std::vector<int> out;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const ThorObject& o = scene.objects[i];
    if (!is_stationary(o) || o.type == "Floor" || reveals_target(o, target, categories)) continue;
    out.push_back(static_cast<int>(i));
  }
  return out;
}

std::vector<runtime::KnownObject> known_objects_of(const SearchWorld& world, const std::vector<int>& known,
                                                   const CategoryOf& categories) {
  std::vector<runtime::KnownObject> out;
  const auto& objects = world.scene().objects;
  for (int i : known) {
    const ThorObject& o = objects[static_cast<size_t>(i)];
    runtime::KnownObject k;
    k.label = o.type;
    k.category = category_of(o.type, categories);
    // A robot's map knows a piece of furniture by its box (a ROS marker's pose and scale):
    // its centre is where the object is, for the prior's scene graph as for the map.
    k.position = o.box_center;
    k.box = runtime::Box3{o.box_center - o.box_size / 2, o.box_center + o.box_size / 2};
    k.key = o.id;
    // The room as a home's map names it ("living room"), for the prior's P(room | target).
    k.room = room_name(world.room_type_of_object(i));
    // Only a parent listed before it (the scene graph joins an object to an existing one).
    const auto parent = std::find(known.begin(), known.begin() + static_cast<long>(out.size()), o.parent);
    k.parent = o.parent >= 0 && parent != known.begin() + static_cast<long>(out.size())
                   ? static_cast<int>(parent - known.begin())
                   : -1;
    out.push_back(std::move(k));
  }
  return out;
}

std::shared_ptr<const runtime::SearchMap> make_search_map(const SearchWorld& world, const std::vector<int>& known,
                                                          const CategoryOf& categories,
                                                          const runtime::DetectorRates& target,
                                                          const runtime::SearchMapOptions& options) {
  // A home's map shows its walls: they block the searcher's sight as they block the camera's.
  return std::make_shared<const runtime::SearchMap>(world.grid(), known_objects_of(world, known, categories), target,
                                                    options, world.walls());
}

}  // namespace gnnav::sim
