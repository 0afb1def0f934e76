#include "gnnav/sim/home_layouts.h"

#include <set>

#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/common/random.h"
#include "gnnav/sim/known_map.h"
#include "gnnav/sim/thor_links.h"

namespace gnnav::sim {

namespace {

bool is_place(const ThorObject& o) { return o.receptacle && is_stationary(o) && o.type != "Floor"; }

// Whether `o` is (transitively) held by `holder` (index), through first parents.
bool held_by(const ThorScene& s, int o, int holder) {
  for (int p = s.objects[static_cast<size_t>(o)].parent, guard = 0; p >= 0 && guard < 64;
       p = s.objects[static_cast<size_t>(p)].parent, ++guard)
    if (p == holder) return true;
  return false;
}

// The receptacle a moved object goes to (index), or -1 when it stays.
int draw_receptacle(const ThorScene& s, int object, const std::map<std::string, double>& seen, Rng& rng) {
  const ThorObject& o = s.objects[static_cast<size_t>(object)];
  std::map<std::string, int> instances;
  for (const auto& r : s.objects)
    if (is_place(r)) ++instances[r.type];
  std::vector<std::pair<int, double>> choices;
  double total = 0;
  for (size_t i = 0; i < s.objects.size(); ++i) {
    const ThorObject& r = s.objects[i];
    const auto w = seen.find(r.type);
    if (!is_place(r) || w == seen.end() || static_cast<int>(i) == o.parent) continue;
    choices.emplace_back(static_cast<int>(i), w->second / instances[r.type]);
    total += choices.back().second;
  }
  if (choices.empty() || !(total > 0)) return -1;
  double u = rng.uniform_double() * total;
  for (const auto& [i, w] : choices)
    if ((u -= w) < 0) return i;
  return choices.back().first;
}

// Where on (or in) the receptacle the object's box centre lands.
Eigen::Vector3f landing(const ThorObject& r, const ThorObject& o, Rng& rng) {
  const Eigen::Vector3f half_r = r.box_size / 2, half_o = o.box_size / 2;
  Eigen::Vector3f c = r.box_center;
  for (int axis : {0, 2}) {
    const float room = std::max(0.0f, half_r[axis] - half_o[axis]);
    c[axis] += (2 * rng.uniform_float() - 1) * room;
  }
  c.y() = r.openable ? r.box_center.y() - half_r.y() + half_o.y() + 0.02f : r.box_center.y() + half_r.y() + half_o.y();
  return c;
}

void move_object(ThorScene& s, int object, int receptacle, Rng& rng) {
  ThorObject& o = s.objects[static_cast<size_t>(object)];
  const Eigen::Vector3f shift = landing(s.objects[static_cast<size_t>(receptacle)], o, rng) - o.box_center;
  for (size_t i = 0; i < s.objects.size(); ++i)
    if (static_cast<int>(i) == object || held_by(s, static_cast<int>(i), object)) {
      s.objects[i].position += shift;
      s.objects[i].box_center += shift;
    }
  o.parents = {s.objects[static_cast<size_t>(receptacle)].id};
  o.parent = receptacle;
}

}  // namespace

SeenOn seen_on(const std::vector<ThorScene>& scenes) {
  SeenOn out;
  for (const ThorScene& scene : scenes)
    for (const ThorObject& o : scene.objects) {
      if (!o.pickupable) continue;
      std::set<std::string> holders;
      for (const auto& pid : o.parents)
        if (const int p = scene.find(pid); p >= 0 && is_place(scene.objects[static_cast<size_t>(p)]))
          holders.insert(scene.objects[static_cast<size_t>(p)].type);
      for (const auto& h : holders) out[room_type_of(scene.name)][o.type][h] += 1;
    }
  return out;
}

ThorScene next_layout(const ThorScene& today, const SeenOn& seen, int day, const LayoutOptions& options) {
  if (!(options.move_probability >= 0 && options.move_probability <= 1))
    throw Error("layouts: the move probability must be in [0, 1]");
  ThorScene s = today;
  Rng rng(options.seed ^ fnv1a64(today.name + "/day" + std::to_string(day)));
  const auto room = seen.find(room_type_of(today.name));
  for (size_t i = 0; i < s.objects.size(); ++i) {
    if (!s.objects[i].pickupable || rng.uniform_double() >= options.move_probability || room == seen.end()) continue;
    const auto types = room->second.find(s.objects[i].type);
    if (types == room->second.end()) continue;
    if (const int r = draw_receptacle(s, static_cast<int>(i), types->second, rng);
        r >= 0 && !held_by(s, r, static_cast<int>(i)))
      move_object(s, static_cast<int>(i), r, rng);
  }
  return s;
}

std::vector<ThorScene> make_layouts(const ThorScene& home, const SeenOn& seen, int days, const LayoutOptions& options) {
  std::vector<ThorScene> out{home};
  for (int d = 1; d < days; ++d) out.push_back(next_layout(out.back(), seen, d, options));
  return out;
}

namespace {

void write_vec3(JsonWriter& w, const char* key, const Eigen::Vector3f& v) {
  w.key(key)
      .begin_object()
      .field("x", static_cast<double>(v.x()))
      .field("y", static_cast<double>(v.y()))
      .field("z", static_cast<double>(v.z()))
      .end_object();
}

}  // namespace

std::string thor_scene_json(const ThorScene& scene) {
  JsonWriter w(2);
  w.begin_object();
  for (const ThorObject& o : scene.objects) {
    w.key(o.id).begin_object().field("objectId", o.id).field("objectType", o.type);
    write_vec3(w, "position", o.position);
    w.key("axisAlignedBoundingBox").begin_object();
    write_vec3(w, "center", o.box_center);
    write_vec3(w, "size", o.box_size);
    w.end_object();
    w.key("parentReceptacles").begin_array();
    for (const auto& p : o.parents) w.value(p);
    w.end_array();
    w.field("receptacle", o.receptacle)
        .field("pickupable", o.pickupable)
        .field("moveable", o.moveable)
        .field("openable", o.openable);
    w.field("isOpen", o.is_open)
        .field("toggleable", o.toggleable)
        .field("isToggled", o.is_toggled)
        .field("sliceable", o.sliceable);
    w.field("cookable", o.cookable).field("dirtyable", o.dirtyable).field("isDirty", o.is_dirty);
    w.end_object();
  }
  w.end_object();
  return w.str();
}

std::vector<ThorScene> load_layouts(const std::filesystem::path& dir, const std::string& name, int days) {
  std::vector<ThorScene> out;
  for (int k = 0; k < days; ++k) {
    const auto path = dir / (name + "_ep" + std::to_string(k) + ".json");
    if (!std::filesystem::exists(path))
      throw Error(path.string() + ": missing (--layouts needs " + name + "_ep0.json .. _ep" + std::to_string(days - 1) +
                  ".json)");
    out.push_back(load_thor_scene(path));
    out.back().name = name;
  }
  return out;
}

}  // namespace gnnav::sim
