#include "gnnav/eval/thor_tasks.h"

#include <cctype>
#include <map>

#include "gnnav/sim/known_map.h"

namespace gnnav::eval {
namespace {

std::string class_of(const std::string& type) {
  if (type == "SinkBasin") return "sink";
  if (type == "Sink") return "sinkfixture";
  std::string s;
  for (char c : type) s.push_back(static_cast<char>(std::tolower(static_cast<unsigned char>(c))));
  return s;
}

}  // namespace

bool thor_switchable(const sim::ThorObject& o) { return o.toggleable || o.type == "StoveBurner"; }

std::vector<runtime::TaskObject> thor_task_objects(const sim::ThorScene& scene, bool items_seen,
                                                   std::vector<int>* index) {
  if (index) index->clear();
  std::vector<runtime::TaskObject> out;
  std::map<std::string, int> count;
  std::vector<std::string> names(scene.objects.size());
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const std::string c = class_of(scene.objects[i].type);
    const int n = ++count[c];
    names[i] = n == 1 ? c : c + "_" + std::to_string(n);
  }
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const sim::ThorObject& o = scene.objects[i];
    if (o.type == "Floor") continue;
    runtime::TaskObject t;
    t.name = names[i];
    t.type = class_of(o.type);
    t.item = o.pickupable;
    t.receptacle = o.receptacle;
    t.openable = o.openable;
    t.open = o.is_open;
    t.toggleable = thor_switchable(o);
    t.is_on = o.is_toggled;
    t.cooker = o.type == "Microwave" || o.type == "Toaster" || o.type == "StoveBurner";
    t.sink = o.type == "SinkBasin";
    t.faucet = o.type == "Faucet";
    t.knife = o.type == "Knife";
    t.sliceable = o.sliceable;
    t.seen = items_seen || sim::is_stationary(o);  // the robot knows the fixed furniture (known_map.h)
    // Where an unseen item is, the robot does not know: only a seen item is inside something.
    for (const auto& pid : t.seen ? o.parents : std::vector<std::string>{}) {
      const int p = scene.find(pid);
      if (p >= 0 && scene.objects[static_cast<size_t>(p)].openable) t.inside = names[static_cast<size_t>(p)];
    }
    out.push_back(std::move(t));
    if (index) index->push_back(static_cast<int>(i));
  }
  return out;
}

}  // namespace gnnav::eval
