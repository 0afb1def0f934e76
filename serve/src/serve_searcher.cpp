#include "gnnav/serve/serve_searcher.h"

#include <cmath>

#include "gnnav/common/error.h"
#include "gnnav/runtime/detector_profile.h"
#include "gnnav/runtime/search_map.h"
#include "gnnav/runtime/searcher_setup.h"

namespace gnnav::serve {
namespace {

const JsonValue& member(const JsonValue& o, const char* k) {
  const JsonValue* v = o.find(k);
  if (v == nullptr) throw Error(std::string("request: missing \"") + k + "\"");
  return *v;
}

double number_in(const JsonValue& o, const char* k, double fallback) {
  const JsonValue* v = o.find(k);
  if (v == nullptr) return fallback;
  if (!v->is(JsonValue::Type::kNumber) || !std::isfinite(v->number()))
    throw Error(std::string("request: \"") + k + "\" must be a number");
  return v->number();
}

std::vector<double> numbers(const JsonValue& v, size_t n, const char* what) {
  if (!v.is(JsonValue::Type::kArray) || v.array().size() != n)
    throw Error(std::string("request: \"") + what + "\" must be an array of " + std::to_string(n) + " numbers");
  std::vector<double> out;
  for (const JsonValue& x : v.array()) {
    if (!x.is(JsonValue::Type::kNumber) || !std::isfinite(x.number()))
      throw Error(std::string("request: \"") + what + "\" must hold finite numbers");
    out.push_back(x.number());
  }
  return out;
}

runtime::SearcherOptions options_of(const JsonValue& req) {
  runtime::SearcherOptions o;
  const JsonValue* opts = req.find("options");
  if (opts == nullptr) return o;
  if (!opts->is(JsonValue::Type::kObject)) throw Error("request: \"options\" must be an object {name: number}");
  for (const auto& [name, v] : opts->object()) {
    if (!v.is(JsonValue::Type::kNumber) && !v.is(JsonValue::Type::kBool))
      throw Error("request: searcher option \"" + name + "\" must be a number");
    try {
      runtime::set_searcher_option(o, name, v.is(JsonValue::Type::kBool) ? (v.boolean() ? 1 : 0) : v.number());
    } catch (const Error& e) {
      throw Error(std::string("request: ") + e.what());
    }
  }
  return o;
}

runtime::DetectorRates rates_of(const JsonValue& req, const std::string& target) {
  const JsonValue* d = req.find("detector");
  const JsonValue* profile = req.find("detector_profile");
  if (d != nullptr && profile != nullptr) throw Error("request: give \"detector\" or \"detector_profile\", not both");
  if (profile != nullptr) {
    if (!profile->is(JsonValue::Type::kString)) throw Error("request: \"detector_profile\" must be a file path");
    const JsonValue* room = req.find("room_type");
    if (room != nullptr && !room->is(JsonValue::Type::kString)) throw Error("request: \"room_type\" must be a string");
    return runtime::DetectorProfile::load(profile->string()).get(room ? room->string() : "", target);
  }
  runtime::DetectorRates r = runtime::DetectorProfile::kDefault;
  if (d == nullptr) return r;
  if (!d->is(JsonValue::Type::kObject)) throw Error("request: \"detector\" must be an object");
  r.true_positive = number_in(*d, "true_positive", r.true_positive);
  r.false_positive = number_in(*d, "false_positive", r.false_positive);
  r.range_m = number_in(*d, "range_m", r.range_m);
  if (const JsonValue* h = d->find("hard_range")) {
    if (!h->is(JsonValue::Type::kBool)) throw Error("request: \"hard_range\" must be true or false");
    r.hard_range = h->boolean();
  }
  if (!(r.true_positive > 0 && r.true_positive <= 1 && r.false_positive >= 0 && r.false_positive < 1 && r.range_m > 0 &&
        r.range_m < 100))
    throw Error("request: \"detector\" needs true_positive in (0, 1], false_positive in [0, 1), range_m in (0, 100)");
  return r;
}

void write_pose(JsonWriter& out, const runtime::OccupancyGrid& g, const runtime::Pose& p) {
  const auto c = g.cell_center(p.cell);
  out.begin_array().value(c[0]).value(c[1]).value(p.heading).end_array();
}

}  // namespace

void ServeSearcher::start(const JsonValue& req, const runtime::SceneGraph& known,
                          const std::optional<runtime::OccupancyGrid>& grid, const std::vector<char>& walls,
                          JsonWriter& out) {
  if (!grid) throw Error("request: no map (send set_map first)");
  if (known.size() == 0) throw Error("request: no known objects (send add_objects first)");
  const JsonValue& t = member(req, "target");
  if (!t.is(JsonValue::Type::kString)) throw Error("request: \"target\" must be a string");
  const runtime::LabelMapping m = mapper_.map_target(t.string());  // the object to find: relatives too
  if (m.category < 0)
    throw Error("request: the target \"" + t.string() + "\" does not map onto the model's vocabulary");
  const runtime::SearcherOptions options = options_of(req);
  const runtime::DetectorRates rates = rates_of(req, t.string());
  auto map =
      std::make_shared<const runtime::SearchMap>(*grid, runtime::known_objects_of(known), rates, options.map, walls);
  searcher_ = runtime::make_model_searcher(model_, std::move(map), m.category, t.string(), options, rooms_);
  labels_.clear();
  for (int i = 0; i < known.size(); ++i) labels_.push_back(known.object(i).label);
  out.key("target").begin_object().field("category", m.category).field("category_name", m.category_name);
  out.field("mapping", runtime::mapping_name(m.how)).end_object();
  out.key("options").begin_object();
  for (const auto& o : runtime::searcher_option_table(options)) out.field(o.name, o.value);
  out.end_object();
}

void ServeSearcher::step(const JsonValue& req, JsonWriter& out) {
  if (!searcher_) throw Error("request: no search started (send search_start first)");
  const runtime::OccupancyGrid& g = searcher_->map().grid();
  const std::vector<double> p = numbers(member(req, "pose"), 3, "pose");
  if (p[2] < 0 || p[2] > 7 || p[2] != std::floor(p[2]) || std::abs(p[0]) > 1e6 || std::abs(p[1]) > 1e6)
    throw Error("request: \"pose\" must be [x, z, heading 0-7] with coordinates in metres");
  const runtime::Pose pose{g.world_to_cell(p[0], p[1]), static_cast<int>(p[2])};
  if (!g.contains(pose.cell)) throw Error("request: \"pose\" is outside the map");
  std::vector<runtime::Detection> ds;
  if (const JsonValue* d = req.find("detections")) {
    if (!d->is(JsonValue::Type::kArray)) throw Error("request: \"detections\" must be an array");
    for (const JsonValue& o : d->array()) {
      if (!o.is(JsonValue::Type::kObject)) throw Error("request: every detection must be an object");
      const JsonValue& l = member(o, "label");
      if (!l.is(JsonValue::Type::kString)) throw Error("request: \"label\" must be a string");
      const std::vector<double> x = numbers(member(o, "position"), 3, "position");
      runtime::Detection det;
      det.label = l.string();
      det.category = mapper_.map(det.label).category;
      det.position = Eigen::Vector3f(static_cast<float>(x[0]), static_cast<float>(x[1]), static_cast<float>(x[2]));
      ds.push_back(std::move(det));
    }
  }
  const runtime::SearchDecision d = searcher_->step(pose, ds);
  out.field("phase", runtime::phase_name(d.phase));
  out.field("action", d.action ? runtime::action_name(*d.action) : "");
  out.key("goal");
  write_pose(out, g, d.goal);
  out.field("area", d.area);
  const bool known_area = d.area >= 0 && static_cast<size_t>(d.area) < labels_.size();
  out.field("area_label", known_area ? labels_[static_cast<size_t>(d.area)] : "");
  out.field("confidence", d.confidence).field("steps", searcher_->steps()).field("found", searcher_->found());
}

}  // namespace gnnav::serve
