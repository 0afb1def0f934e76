#include "gnnav/eval/known_map.h"

namespace gnnav::eval {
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

}  // namespace gnnav::eval
