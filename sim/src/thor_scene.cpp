#include "gnnav/sim/thor_scene.h"

#include <simdjson.h>

#include <algorithm>

#include "gnnav/common/error.h"

namespace gnnav::sim {

int ThorScene::find(const std::string& id) const {
  auto it = std::lower_bound(objects.begin(), objects.end(), id,
                             [](const ThorObject& o, const std::string& k) { return o.id < k; });
  return it != objects.end() && it->id == id ? static_cast<int>(it - objects.begin()) : -1;
}

namespace {

Eigen::Vector3f vec3(simdjson::dom::element e, const std::string& where) {
  double x, y, z;
  if (e["x"].get_double().get(x) || e["y"].get_double().get(y) || e["z"].get_double().get(z))
    throw Error(where + ": expected {\"x\", \"y\", \"z\"} numbers");
  return {static_cast<float>(x), static_cast<float>(y), static_cast<float>(z)};
}

bool flag(simdjson::dom::object o, const char* key) {
  bool b = false;
  return !o[key].get_bool().get(b) && b;
}

}  // namespace

ThorScene load_thor_scene(const std::filesystem::path& path) {
  simdjson::dom::parser parser;
  simdjson::dom::element doc;
  const std::string name = path.string();
  if (auto e = parser.load(name).get(doc); e)
    throw Error(name + ": not a readable AI2-THOR scene: " + simdjson::error_message(e));
  simdjson::dom::object root;
  if (doc.get_object().get(root)) throw Error(name + ": byte 0: expected an object keyed by objectId");
  ThorScene scene;
  scene.name = path.stem().string();
  for (auto [key, value] : root) {
    const std::string where = name + ": object " + std::string(key);
    simdjson::dom::object o;
    if (value.get_object().get(o)) throw Error(where + ": expected a JSON object");
    ThorObject t;
    t.id = std::string(key);
    std::string_view type;
    if (o["objectType"].get_string().get(type)) throw Error(where + ": missing \"objectType\"");
    t.type = std::string(type);
    t.position = vec3(o["position"], where + " position");
    simdjson::dom::object aabb;
    if (!o["axisAlignedBoundingBox"].get_object().get(aabb)) {
      t.box_center = vec3(aabb["center"], where + " axisAlignedBoundingBox.center");
      t.box_size = vec3(aabb["size"], where + " axisAlignedBoundingBox.size");
    } else {
      t.box_center = t.position;
    }
    simdjson::dom::array parents;
    if (!o["parentReceptacles"].get_array().get(parents))
      for (auto p : parents) {
        std::string_view s;
        if (!p.get_string().get(s)) t.parents.emplace_back(s);
      }
    t.receptacle = flag(o, "receptacle");
    t.pickupable = flag(o, "pickupable");
    t.moveable = flag(o, "moveable");
    t.openable = flag(o, "openable");
    t.is_open = flag(o, "isOpen");
    t.toggleable = flag(o, "toggleable");
    t.is_toggled = flag(o, "isToggled");
    t.sliceable = flag(o, "sliceable");
    t.cookable = flag(o, "cookable");
    t.dirtyable = flag(o, "dirtyable");
    t.is_dirty = flag(o, "isDirty");
    scene.objects.push_back(std::move(t));
  }
  std::sort(scene.objects.begin(), scene.objects.end(),
            [](const ThorObject& a, const ThorObject& b) { return a.id < b.id; });
  for (auto& o : scene.objects)
    for (const auto& p : o.parents)
      if (int i = scene.find(p); i >= 0) {
        o.parent = i;
        break;
      }
  if (scene.objects.empty()) throw Error(name + ": the scene has no objects");
  return scene;
}

}  // namespace gnnav::sim
