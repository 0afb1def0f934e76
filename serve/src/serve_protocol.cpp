// The `gnnav serve` protocol (docs/serve.md).
#include "gnnav/serve/serve_protocol.h"
#include "gnnav/serve/prior_query.h"
#include "gnnav/serve/serve_memory.h"
#include "gnnav/serve/serve_searcher.h"

#include <cmath>
#include <optional>
#include <string>

#include "gnnav/common/error.h"
#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/runtime/grid_planner.h"
#include "gnnav/runtime/label_mapper.h"
#include "gnnav/runtime/labelled_model.h"
#include "gnnav/runtime/map_io.h"
#include "gnnav/runtime/search_session.h"

namespace gnnav::serve {

class ServeProtocol::Impl {
 public:
  explicit Impl(const ServeOptions& a)
      : labelled_(a.model, a.vectors, a.labels),
        model_(labelled_.model()),
        mapper_(&labelled_.mapper()),
        memory_(a.allow_save),
        rooms_(labelled_.vectors()
                   ? std::optional<runtime::RoomPrior>(std::in_place, *labelled_.vectors(), model_.vocabulary())
                   : std::nullopt),
        searcher_(model_, *mapper_, rooms_ ? &*rooms_ : nullptr) {}

  // Handles one request line; always returns one response line.
  std::string handle(std::string_view line) {
    JsonWriter out(0);
    out.begin_object();
    const JsonValue* id = nullptr;
    JsonValue req;
    try {
      req = JsonValue::parse(std::string(line), "request");
      if (!req.is(JsonValue::Type::kObject)) throw Error("request: expected a JSON object");
      id = req.find("id");
      if (id != nullptr) out.key("id").raw(serialize_id(*id));
      const std::string op = string_field(req, "op");
      out.field("op", op);
      JsonWriter body(0);
      if (op == "add_objects")
        add_objects(req, out);
      else if (op == "start")
        start(req, out);
      else if (op == "search_start")
        searcher_.start(req, scene_, grid_, walls_, out);
      else if (op == "search_step")
        searcher_.step(req, out);
      else if (op == "next_area")
        next_area(req, out);
      else if (op == "observe")
        observe(req, out);
      else if (op == "map_label")
        map_label(req, out);
      else if (op == "prior")
        serve::answer_prior_query(model_, *mapper_, rooms_ ? &*rooms_ : nullptr, parse_prior_query(req), out);
      else if (op == "reset")
        reset(out);
      else if (op == "set_map")
        set_map(req, out);
      else if (op == "plan_path")
        plan_path(req, out);
      else if (op == "remember")
        memory_.remember(req, session_ ? session_->scene() : scene_, session_.get(), out);
      else if (op == "forget")
        memory_.forget(req, out);
      else if (op == "save_memory")
        memory_.save(req, out);
      else if (op == "load_memory")
        memory_.load(req, scene_, out);
      else
        throw Error("request: unknown op \"" + op +
                    "\" (expected set_map, add_objects, search_start, search_step, start, next_area, observe, "
                    "plan_path, map_label, prior, reset, "
                    "remember, forget, "
                    "save_memory, load_memory)");
      out.field("ok", true);
    } catch (const Error& e) {
      JsonWriter err(0);
      err.begin_object();
      if (id != nullptr) err.key("id").raw(serialize_id(*id));
      err.field("ok", false).field("error", e.what()).end_object();
      return err.str();
    }
    out.end_object();
    return out.str();
  }

 private:
  static std::string serialize_id(const JsonValue& v) {
    JsonWriter w(0);
    if (v.is(JsonValue::Type::kString))
      w.value(v.string());
    else if (v.is(JsonValue::Type::kNumber))
      w.value(v.number());
    else
      w.null();
    return w.str();
  }
  static const JsonValue& field(const JsonValue& o, const char* k) {
    const JsonValue* v = o.find(k);
    if (v == nullptr) throw Error(std::string("request: missing \"") + k + "\"");
    return *v;
  }
  static std::string string_field(const JsonValue& o, const char* k) {
    const JsonValue& v = field(o, k);
    if (!v.is(JsonValue::Type::kString)) throw Error(std::string("request: \"") + k + "\" must be a string");
    return v.string();
  }
  static Eigen::Vector3f position(const JsonValue& o) {
    const JsonValue& p = field(o, "position");
    if (!p.is(JsonValue::Type::kArray) || p.array().size() != 3) throw Error("request: \"position\" must be [x, y, z]");
    Eigen::Vector3f v;
    for (int i = 0; i < 3; ++i) {
      if (!p.array()[static_cast<size_t>(i)].is(JsonValue::Type::kNumber))
        throw Error("request: \"position\" must hold numbers");
      v[i] = static_cast<float>(p.array()[static_cast<size_t>(i)].number());
    }
    return v;
  }
  // "box_min" and "box_max" together ([x, y, z] each, min <= max), or neither.
  static std::optional<runtime::Box3> box(const JsonValue& o) {
    const JsonValue* lo = o.find("box_min");
    const JsonValue* hi = o.find("box_max");
    if (lo == nullptr && hi == nullptr) return std::nullopt;
    if (lo == nullptr || hi == nullptr) throw Error("request: give both \"box_min\" and \"box_max\", or neither");
    runtime::Box3 b{vector3(*lo, "box_min"), vector3(*hi, "box_max")};
    if (!(b.min.array() <= b.max.array()).all()) throw Error("request: \"box_min\" must not exceed \"box_max\"");
    return b;
  }
  static Eigen::Vector3f vector3(const JsonValue& p, const char* name) {
    if (!p.is(JsonValue::Type::kArray) || p.array().size() != 3)
      throw Error(std::string("request: \"") + name + "\" must be [x, y, z]");
    Eigen::Vector3f v;
    for (int i = 0; i < 3; ++i) {
      const JsonValue& x = p.array()[static_cast<size_t>(i)];
      if (!x.is(JsonValue::Type::kNumber) || !std::isfinite(x.number()))
        throw Error(std::string("request: \"") + name + "\" must hold finite numbers");
      v[i] = static_cast<float>(x.number());
    }
    return v;
  }
  static bool flag(const JsonValue& o, const char* k) {
    const JsonValue* v = o.find(k);
    if (v == nullptr) return false;
    if (!v->is(JsonValue::Type::kBool)) throw Error(std::string("request: \"") + k + "\" must be true or false");
    return v->boolean();
  }
  static int integer(const JsonValue& o, const char* k, int fallback) {
    const JsonValue* v = o.find(k);
    if (v == nullptr) return fallback;
    if (!v->is(JsonValue::Type::kNumber) || !(std::abs(v->number()) <= 1e9) ||
        v->number() != static_cast<double>(static_cast<int>(v->number())))
      throw Error(std::string("request: \"") + k + "\" must be an integer");
    return static_cast<int>(v->number());
  }
  static void write_mapping(JsonWriter& out, const runtime::LabelMapping& m) {
    out.field("category", m.category)
        .field("category_name", m.category_name)
        .field("mapping", runtime::mapping_name(m.how));
  }

  runtime::Detection detection(const JsonValue& o, int scene_size) {
    if (!o.is(JsonValue::Type::kObject)) throw Error("request: every object must be a JSON object");
    runtime::Detection d;
    d.label = string_field(o, "label");
    d.position = position(o);
    d.stationary = flag(o, "stationary");
    d.parent = integer(o, "parent", -1);
    if (d.parent >= scene_size) throw Error("request: \"parent\" " + std::to_string(d.parent) + " is not an object id");
    d.category = mapper_->map(d.label).category;
    return d;
  }

  void add_objects(const JsonValue& req, JsonWriter& out) {
    if (session_)
      throw Error("request: add_objects is for the known objects before start; use observe during a search");
    const JsonValue& objs = field(req, "objects");
    if (!objs.is(JsonValue::Type::kArray)) throw Error("request: \"objects\" must be an array");
    out.key("objects").begin_array();
    for (const JsonValue& o : objs.array()) {
      const runtime::Detection d = detection(o, scene_.size());
      runtime::SceneObject so{d.label, d.category, d.position, std::nullopt, d.stationary, d.parent, {}, {}};
      if (const JsonValue* k = o.find("key")) {
        if (!k->is(JsonValue::Type::kString))
          throw Error("request: \"key\" must be a string (the map's name for the object)");
        so.key = k->string();
      }
      if (const JsonValue* r = o.find("room")) {
        if (!r->is(JsonValue::Type::kString))
          throw Error("request: \"room\" must be a string (the room of the home the object stands in)");
        so.room = r->string();
      }
      so.box = box(o);
      const int new_id = scene_.add(so);
      out.begin_object().field("id", new_id);
      write_mapping(out, mapper_->map(d.label));
      out.end_object();
    }
    out.end_array();
  }

  void start(const JsonValue& req, JsonWriter& out) {
    const std::string target = string_field(req, "target");
    const auto m = mapper_->map(target);
    if (m.category < 0) throw Error("request: the target \"" + target + "\" does not map onto the model's vocabulary");
    runtime::SearchOptions o;
    o.max_steps = integer(req, "max_steps", runtime::SearchOptions{}.max_steps);  // the library's default
    session_ = std::make_unique<runtime::SearchSession>(model_, scene_, m.category, o);
    memory_.attach(scene_, *session_, target, req, out);
    out.key("target").begin_object();
    write_mapping(out, m);
    out.end_object();
  }

  runtime::SearchSession& session() {
    if (!session_) throw Error("request: no search started (send start first)");
    return *session_;
  }

  // "cost", when given: per scene object id, what getting there costs now (the robot's
  // planner's steps or metres): the area with the most expected progress per cost is chosen.
  static std::vector<double> costs(const JsonValue& req) {
    std::vector<double> out;
    const JsonValue* c = req.find("cost");
    if (c == nullptr) return out;
    if (!c->is(JsonValue::Type::kArray))
      throw Error("request: \"cost\" must be an array of numbers, one per object id");
    for (const JsonValue& v : c->array()) {
      if (!v.is(JsonValue::Type::kNumber) || !std::isfinite(v.number()) || v.number() < 0)
        throw Error("request: \"cost\" holds a value that is not a finite number >= 0");
      out.push_back(v.number());
    }
    return out;
  }

  void next_area(const JsonValue& req, JsonWriter& out) {
    auto& s = session();
    const std::vector<double> cost = costs(req);
    const auto a = req.find("cost") != nullptr ? s.next_area(cost) : s.next_area();
    out.field("done", !a.has_value()).field("found", s.found()).field("steps", s.steps());
    if (!a) return;
    out.key("area").begin_object().field("object", a->object).field("label", s.scene().object(a->object).label);
    const auto p = s.scene().object(a->object).position;
    out.key("position")
        .begin_array()
        .value(static_cast<double>(p.x()))
        .value(static_cast<double>(p.y()))
        .value(static_cast<double>(p.z()))
        .end_array();
    out.field("probability", a->probability).field("share", a->share).key("because").begin_array();
    for (const auto& [nid, w] : a->because)
      out.begin_object()
          .field("object", nid)
          .field("label", s.scene().object(nid).label)
          .field("weight", w)
          .end_object();
    out.end_array().end_object();
  }

  void observe(const JsonValue& req, JsonWriter& out) {
    auto& s = session();
    s.record_steps(integer(req, "steps", 0));
    std::vector<runtime::Detection> ds;
    const JsonValue* d = req.find("detections");
    if (d != nullptr) {
      if (!d->is(JsonValue::Type::kArray)) throw Error("request: \"detections\" must be an array");
      for (const JsonValue& o : d->array()) ds.push_back(detection(o, s.scene().size()));
    }
    const bool found = s.observe(ds);
    out.field("found", found).field("done", s.done()).field("steps", s.steps());
  }

  // The occupancy grid: an AI2-THOR reachable-positions file, a ROS map_server YAML, or the
  // grid itself ({"origin_x", "origin_z", "resolution", "width", "height", "cells"}: row-major,
  // 0 free, 1 occupied, 2 unknown; as `gnnav search --trace` writes it).
  void set_map(const JsonValue& req, JsonWriter& out) {
    const JsonValue* thor = req.find("thor_reachable");
    const JsonValue* ros = req.find("ros_map");
    const JsonValue* inline_grid = req.find("grid");
    if ((thor != nullptr) + (ros != nullptr) + (inline_grid != nullptr) != 1)
      throw Error("request: set_map needs exactly one of \"thor_reachable\" or \"ros_map\" (a file path) or \"grid\"");
    walls_.clear();
    if (inline_grid != nullptr) {
      grid_ = grid_of(*inline_grid);
      walls_ = walls_of(*inline_grid, *grid_);
    } else {
      const JsonValue& path = thor != nullptr ? *thor : *ros;
      if (!path.is(JsonValue::Type::kString)) throw Error("request: the map path must be a string");
      grid_ = thor != nullptr ? runtime::load_thor_reachable(path.string()) : runtime::load_ros_map(path.string());
    }
    const double inflate = req.find("inflate_m") != nullptr ? field(req, "inflate_m").number() : 0.0;
    if (inflate > 0) grid_ = grid_->inflate(inflate);
    out.field("width", grid_->width()).field("height", grid_->height()).field("resolution", grid_->resolution());
    out.field("free_cells", static_cast<uint64_t>(grid_->count(runtime::CellState::kFree)));
  }

  // A home's walls, optional in an inline grid: "walls", one 0 or 1 per cell (they block sight).
  static std::vector<char> walls_of(const JsonValue& g, const runtime::OccupancyGrid& grid) {
    const JsonValue* w = g.find("walls");
    if (w == nullptr) return {};
    if (!w->is(JsonValue::Type::kArray) || w->array().size() != grid.cells().size())
      throw Error("request: grid \"walls\" must hold width x height values");
    std::vector<char> out;
    for (const JsonValue& c : w->array()) {
      if (!c.is(JsonValue::Type::kNumber) || !(c.number() == 0 || c.number() == 1))
        throw Error("request: grid wall " + std::to_string(out.size()) + " must be 0 or 1");
      out.push_back(static_cast<char>(c.number()));
    }
    return out;
  }

  static runtime::OccupancyGrid grid_of(const JsonValue& g) {
    if (!g.is(JsonValue::Type::kObject)) throw Error("request: \"grid\" must be an object");
    auto num = [&](const char* k) {
      const JsonValue& v = field(g, k);
      if (!v.is(JsonValue::Type::kNumber) || !std::isfinite(v.number()))
        throw Error(std::string("request: grid \"") + k + "\" must be a number");
      return v.number();
    };
    const double res = num("resolution"), w = num("width"), h = num("height");
    if (!(res > 0 && res < 100) || w < 1 || h < 1 || w * h > 1e8 || w != std::floor(w) || h != std::floor(h))
      throw Error("request: grid needs a resolution in (0, 100) m and whole width and height of at most 1e8 cells");
    const JsonValue& cells = field(g, "cells");  // checked before the grid is allocated
    if (!cells.is(JsonValue::Type::kArray) || cells.array().size() != static_cast<size_t>(w * h))
      throw Error("request: grid \"cells\" must hold width x height values");
    runtime::OccupancyGrid grid(num("origin_x"), num("origin_z"), res, static_cast<int>(w), static_cast<int>(h));
    for (size_t i = 0; i < cells.array().size(); ++i) {
      const JsonValue& c = cells.array()[i];
      if (!c.is(JsonValue::Type::kNumber) || !(c.number() == 0 || c.number() == 1 || c.number() == 2))
        throw Error("request: grid cell " + std::to_string(i) + " must be 0 (free), 1 (occupied) or 2 (unknown)");
      grid.set({static_cast<int>(i % static_cast<size_t>(w)), static_cast<int>(i / static_cast<size_t>(w))},
               static_cast<runtime::CellState>(static_cast<int>(c.number())));
    }
    return grid;
  }

  // Actions from a pose to the nearest viewpoint of an object (by id) or of a point.
  void plan_path(const JsonValue& req, JsonWriter& out) {
    if (!grid_) throw Error("request: no map (send set_map first)");
    const JsonValue& from = field(req, "from");
    if (!from.is(JsonValue::Type::kArray) || from.array().size() != 3)
      throw Error("request: \"from\" must be [x, z, heading 0-7]");
    double f[3];
    for (int i = 0; i < 3; ++i) {
      if (!from.array()[static_cast<size_t>(i)].is(JsonValue::Type::kNumber))
        throw Error("request: \"from\" must hold numbers");
      f[i] = from.array()[static_cast<size_t>(i)].number();
    }
    std::array<double, 2> goal;
    if (const JsonValue* obj = req.find("object")) {
      const int o = integer(req, "object", -1);
      const runtime::SceneGraph& sc = session_ ? session_->scene() : scene_;
      if (!obj->is(JsonValue::Type::kNumber) || o < 0 || o >= sc.size())
        throw Error("request: \"object\" is not an object id");
      goal = {sc.object(o).position.x(), sc.object(o).position.z()};
    } else {
      const Eigen::Vector3f p = position(req);
      goal = {p.x(), p.z()};
    }
    if (!(std::abs(f[0]) <= 1e6 && std::abs(f[1]) <= 1e6 && f[2] >= 0 && f[2] <= 7))
      throw Error("request: \"from\" must be [x, z, heading 0-7] with coordinates in metres");
    const runtime::Pose start{grid_->world_to_cell(f[0], f[1]), static_cast<int>(f[2])};
    runtime::ViewpointOptions vo;
    vo.require_line_of_sight = flag(req, "line_of_sight");
    const auto plan = runtime::GridPlanner(*grid_).plan_to_viewpoint(start, goal, vo);
    out.field("found", plan.found());
    if (!plan.found()) {
      out.field("reason", plan.reason);
      return;
    }
    out.key("actions").begin_array();
    for (auto a : plan.actions) out.value(runtime::action_name(a));
    out.end_array();
    const auto& end = plan.states.back();
    const auto c = grid_->cell_center(end.cell);
    out.key("end").begin_array().value(c[0]).value(c[1]).value(end.heading).end_array();
  }

  void map_label(const JsonValue& req, JsonWriter& out) {
    const runtime::LabelMapping m = mapper_->map(string_field(req, "label"));
    write_mapping(out, m);
    out.field("rule", m.rule);
  }

  void reset(JsonWriter& out) {
    session_.reset();
    searcher_.reset();
    scene_ = runtime::SceneGraph();
    out.field("objects", 0);
  }

  runtime::LabelledModel labelled_;
  const runtime::RuntimeModel& model_;
  const runtime::LabelMapper* mapper_;
  runtime::SceneGraph scene_;
  std::unique_ptr<runtime::SearchSession> session_;
  std::optional<runtime::OccupancyGrid> grid_;
  std::vector<char> walls_;  // per grid cell, a home's walls (empty: none)
  ServeMemory memory_;
  std::optional<runtime::RoomPrior> rooms_;  // with word vectors: the rooms a map names are weighed
  ServeSearcher searcher_;
};

ServeProtocol::ServeProtocol(const ServeOptions& options) : impl_(std::make_unique<Impl>(options)) {}
ServeProtocol::~ServeProtocol() = default;
std::string ServeProtocol::handle(std::string_view line) { return impl_->handle(line); }

StreamEnd serve_stream(ServeProtocol& protocol, std::FILE* in, std::FILE* out, std::size_t max_line) {
  std::string line;
  while (true) {
    line.clear();
    bool too_long = false;
    int c;
    while ((c = std::getc(in)) != EOF && c != '\n') {
      if (line.size() < max_line)
        line.push_back(static_cast<char>(c));
      else
        too_long = true;
    }
    if (c == EOF && line.empty() && !too_long) return StreamEnd::kInputClosed;
    if (!line.empty() && line.back() == '\r') line.pop_back();
    if (line.find_first_not_of(" \t") == std::string::npos && !too_long) {
      if (c == EOF) return StreamEnd::kInputClosed;
      continue;
    }
    std::string response;
    if (too_long) {
      JsonWriter err(0);
      err.begin_object()
          .field("ok", false)
          .field("error", "request: longer than " + std::to_string(max_line >> 20) + " MiB, refused")
          .end_object();
      response = err.str();
    } else if (c == EOF) {
      // The client closed its end in the middle of a line: the request may be cut short.
      JsonWriter err(0);
      err.begin_object()
          .field("ok", false)
          .field("error", "request: cut off by the end of input (no newline)")
          .end_object();
      response = err.str();
    } else {
      response = protocol.handle(line);
    }
    response.push_back('\n');
    if (std::fwrite(response.data(), 1, response.size(), out) != response.size() || std::fflush(out) != 0) {
      return StreamEnd::kOutputClosed;
    }
    if (c == EOF) return StreamEnd::kInputClosed;
  }
}

}  // namespace gnnav::serve
