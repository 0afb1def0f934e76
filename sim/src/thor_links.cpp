#include "gnnav/sim/thor_links.h"

#include <algorithm>
#include <charconv>
#include <set>

namespace gnnav::sim {

std::string room_name(const std::string& room_type) {
  std::string out = room_type;
  std::replace(out.begin(), out.end(), '_', ' ');
  return out;
}

std::string room_type_of(const std::string& floorplan) {
  const std::string prefix = "FloorPlan";
  if (floorplan.rfind(prefix, 0) != 0) return "";
  int n = 0;
  const char* b = floorplan.data() + prefix.size();
  const char* e = floorplan.data() + floorplan.size();
  const auto [p, ec] = std::from_chars(b, e, n);
  if (ec != std::errc() || (p != e && std::string_view(p, static_cast<size_t>(e - p)) != "_physics")) return "";
  if (n >= 1 && n <= 30) return "kitchen";
  if (n >= 201 && n <= 230) return "living_room";
  if (n >= 301 && n <= 330) return "bedroom";
  if (n >= 401 && n <= 430) return "bathroom";
  return "";
}

const std::vector<std::string>& room_types() {
  static const std::vector<std::string> t = {"kitchen", "living_room", "bedroom", "bathroom"};
  return t;
}

bool ThorLinkTruth::is_linked(int32_t a, int32_t b) const {
  const std::array<int32_t, 2> p = {std::min(a, b), std::max(a, b)};
  return std::binary_search(linked.begin(), linked.end(), p);
}

bool ThorLinkTruth::is_linked_in(const std::string& room, int32_t a, int32_t b) const {
  const auto it = linked_in.find(room);
  if (it == linked_in.end()) return false;
  const std::array<int32_t, 2> p = {std::min(a, b), std::max(a, b)};
  return std::binary_search(it->second.begin(), it->second.end(), p);
}

ThorLinkTruth thor_link_truth(const std::vector<ThorScene>& scenes, const ThorLinkOptions& options) {
  ThorLinkTruth t;
  const std::set<std::string> structure(options.structure.begin(), options.structure.end());
  std::set<std::string> types, dropped;
  for (const auto& s : scenes)
    for (const auto& o : s.objects) (structure.count(o.type) ? dropped : types).insert(o.type);
  t.categories.assign(types.begin(), types.end());
  t.dropped.assign(dropped.begin(), dropped.end());
  auto index = [&](const std::string& type) {
    const auto it = std::lower_bound(t.categories.begin(), t.categories.end(), type);
    return it != t.categories.end() && *it == type ? static_cast<int32_t>(it - t.categories.begin()) : -1;
  };
  const double r2 = options.distance_m * options.distance_m;
  std::set<std::array<int32_t, 2>> all;
  std::map<std::string, std::set<std::array<int32_t, 2>>> per_room;
  std::map<std::string, std::set<int32_t>> present;
  for (const auto& s : scenes) {
    const std::string room = room_type_of(s.name);
    ++t.scenes;
    std::vector<int32_t> cat(s.objects.size());
    for (size_t i = 0; i < s.objects.size(); ++i) {
      cat[i] = index(s.objects[i].type);
      if (cat[i] >= 0) present[room].insert(cat[i]);
    }
    for (size_t i = 0; i < s.objects.size(); ++i) {
      if (cat[i] < 0) continue;
      const auto& oi = s.objects[i];
      for (size_t j = i + 1; j < s.objects.size(); ++j) {
        if (cat[j] < 0 || cat[j] == cat[i]) continue;
        const auto& oj = s.objects[j];
        const bool near = static_cast<double>((oi.position - oj.position).squaredNorm()) < r2;
        const bool inside = std::find(oi.parents.begin(), oi.parents.end(), oj.id) != oi.parents.end() ||
                            std::find(oj.parents.begin(), oj.parents.end(), oi.id) != oj.parents.end();
        if (!near && !inside) continue;
        const std::array<int32_t, 2> p = {std::min(cat[i], cat[j]), std::max(cat[i], cat[j])};
        all.insert(p);
        per_room[room].insert(p);
      }
    }
  }
  t.linked.assign(all.begin(), all.end());
  for (auto& [room, pairs] : per_room) t.linked_in[room].assign(pairs.begin(), pairs.end());
  for (auto& [room, cats] : present) t.present[room].assign(cats.begin(), cats.end());
  return t;
}

}  // namespace gnnav::sim
