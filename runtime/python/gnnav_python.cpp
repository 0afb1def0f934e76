// Python bindings of the runtime (pybind11): what a Python robot stack (Stretch's is) needs to
// load a model, describe the room, map detector labels and drive a search.
//
//   import gnnav
//   model = gnnav.Model("model.safetensors")
//   scene = gnnav.SceneGraph()
//   scene.add("countertop", model.category("countertop"), (1.0, 0.9, 2.0), stationary=True)
//   session = gnnav.SearchSession(model, scene, model.category("knife"), max_steps=100)
//   area = session.next_area()        # {"object": id, "label": ..., "probability": ..., "share": ...,
//                                     #  "because": [...]}
//   area = session.next_area(cost=[...])  # by share / (cost + look cost), cost per object id
//   session.record_steps(12)
//   session.observe([{"label": "knife", "category": ..., "position": (1.1, 0.95, 2.0)}])
//
// The searcher the robot runs (runtime/search/searcher.h), the same one `gnnav eval` scores:
//   grid = gnnav.load_thor_reachable("FloorPlan1.json")   # or load_ros_map, or OccupancyGrid(...)
//   known = [{"label": "CounterTop", "category": model.category("countertop"), "position": (x, y, z),
//             "box_min": (...), "box_max": (...)}, ...]
//   searcher = gnnav.Searcher(model, grid, known, model.category("knife"), "Knife",
//                             detector={"true_positive": 0.7, "false_positive": 0.05, "range_m": 1.8},
//                             options={"look_cost": 4})   # names: gnnav.searcher_options()
//   d = searcher.step((x, z, heading), [{"label": "Knife", "category": c, "position": (x, y, z)}])
//   # {"phase": "searching", "action": "MoveAhead", "goal": (x, z, heading), "area": 3, ...}
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <vector>

#include "gnnav/common/error.h"
#include "gnnav/common/version.h"
#include "gnnav/runtime/detector_profile.h"
#include "gnnav/runtime/home_memory_file.h"
#include "gnnav/runtime/label_mapper.h"
#include "gnnav/runtime/map_io.h"
#include "gnnav/runtime/search_session.h"
#include "gnnav/runtime/searcher_setup.h"
#include "gnnav/serve/prior_query.h"

namespace py = pybind11;
using namespace gnnav;
using namespace gnnav::runtime;

namespace {

Eigen::Vector3f vec3(const std::array<float, 3>& p) { return {p[0], p[1], p[2]}; }

// Detections as Python gives them: {"label", "position", "category"?, "stationary"?, "parent"?}.
std::vector<Detection> detections_of(const std::vector<py::dict>& detections) {
  std::vector<Detection> ds;
  for (const auto& d : detections) {
    Detection x;
    x.label = d["label"].cast<std::string>();
    x.category = d.contains("category") ? d["category"].cast<int>() : -1;
    x.position = vec3(d["position"].cast<std::array<float, 3>>());
    x.stationary = d.contains("stationary") && d["stationary"].cast<bool>();
    x.parent = d.contains("parent") ? d["parent"].cast<int>() : -1;
    ds.push_back(std::move(x));
  }
  return ds;
}

py::dict area_dict(const SceneGraph& scene, const Ranked& r) {
  py::dict d;
  d["object"] = r.object;
  d["label"] = scene.object(r.object).label;
  d["probability"] = r.probability;
  d["share"] = r.share;
  d["logit"] = r.logit;
  py::list because;
  for (const auto& [id, w] : r.because) because.append(py::make_tuple(id, scene.object(id).label, w));
  d["because"] = because;
  return d;
}

py::dict record_dict(const MemoryRecord& r) {
  py::dict d;
  d["label"] = r.label;
  d["place"] = r.place;
  d["day"] = r.day;
  d["missed"] = r.kind == MemoryKind::kMissed;
  return d;
}

void bind_home_memory(py::module_& m) {
  m.def("home_fingerprint", &home_fingerprint, py::arg("home"),
        "The fingerprint of a home: its stationary objects' place names.");
  m.def(
      "place_key", [](const SceneGraph& s, int id) { return place_key(s.object(id)); }, py::arg("scene"),
      py::arg("object"), "The name memory gives a scene object: its key, else label@x,z.");
  py::class_<HomeMemory>(m, "HomeMemory",
                         "Where this home's objects were found, combined with the prior as a Bayesian update.")
      .def(py::init([](const SceneGraph& home, double prior_strength, double half_life_days, double miss_weight) {
             return HomeMemory(home_fingerprint(home), HomeMemoryOptions{prior_strength, half_life_days, miss_weight});
           }),
           py::arg("home"), py::arg("prior_strength") = HomeMemoryOptions{}.prior_strength,
           py::arg("half_life_days") = HomeMemoryOptions{}.half_life_days,
           py::arg("miss_weight") = HomeMemoryOptions{}.miss_weight)
      .def_static(
          "load",
          [](const std::string& path, const SceneGraph& home) {
            return load_home_memory(path, home_fingerprint(home));
          },
          py::arg("path"), py::arg("home"),
          "Loads a memory file; raises gnnav.Error if it is corrupt or of another home.")
      .def(
          "save", [](const HomeMemory& mem, const std::string& path) { save_home_memory(mem, path); }, py::arg("path"),
          "Writes the memory atomically (a temporary file renamed into place).")
      .def(
          "remember", [](HomeMemory& mem, const SearchSession& s) { mem.add(s.memory_records()); }, py::arg("session"),
          "Adds what a search saw (its memory_records).")
      .def(
          "add",
          [](HomeMemory& mem, const std::string& label, const std::string& place, double day, bool missed) {
            mem.add({label, place, day, missed ? MemoryKind::kMissed : MemoryKind::kFound});
          },
          py::arg("label"), py::arg("place"), py::arg("day"), py::arg("missed") = false,
          "One record by hand: found (or not) at a place.")
      .def(
          "forget",
          [](HomeMemory& mem, std::optional<std::string> label) {
            return label ? mem.forget(*label) : mem.forget_all();
          },
          py::arg("label") = py::none(), "Forgets one type, or everything; returns the records removed.")
      .def("belief", &HomeMemory::belief, py::arg("label"), py::arg("places"), py::arg("shares"), py::arg("now"),
           "The posterior over places (place keys) from the prior's shares.")
      .def_property_readonly("fingerprint", &HomeMemory::fingerprint)
      .def_property_readonly("records",
                             [](const HomeMemory& mem) {
                               py::list out;
                               for (const auto& r : mem.records()) out.append(record_dict(r));
                               return out;
                             })
      .def("__len__", &HomeMemory::size);
}

void bind_model(py::module_& m) {
  py::class_<RuntimeModel>(m, "Model", "A link-prediction model (.safetensors from gnnav train), loaded for the robot.")
      .def(py::init([](const std::string& path) { return RuntimeModel::load(path); }), py::arg("path"))
      .def_property_readonly("vocabulary", &RuntimeModel::vocabulary)
      .def(
          "category",
          [](const RuntimeModel& mo, const std::string& name) -> int {
            auto c = mo.category(name);
            return c ? *c : -1;
          },
          py::arg("name"), "the vocabulary index of a category, or -1");
}

void bind_word_vectors(py::module_& m) {
  py::class_<models::WordVectors>(m, "WordVectors",
                                  "A word-vector cache (gnnav embeddings import), for mapping unseen labels by GloVe.")
      .def(py::init([](const std::string& path) { return models::WordVectors::load(path); }), py::arg("path"));
}

py::dict mapping_dict(const LabelMapping& r) {
  py::dict d;
  d["label"] = r.label;
  d["category"] = r.category;
  d["category_name"] = r.category_name;
  d["how"] = mapping_name(r.how);
  d["similarity"] = r.similarity;
  d["rule"] = r.rule;
  return d;
}

void bind_label_mapper(py::module_& m) {
  py::class_<LabelMapper>(
      m, "LabelMapper",
      "Maps detector labels onto the model's categories (exact, normalised, aliases, WordNet, GloVe).")
      .def(py::init([](const RuntimeModel& mo, const models::WordVectors* wv, std::vector<std::string> aliases,
                       bool ai2thor_aliases, double min_similarity, bool wordnet, double relative_step_cost,
                       int max_relative_steps, int min_common_depth) {
             LabelMapperOptions o;
             o.alias_files = std::move(aliases);
             o.ai2thor_aliases = ai2thor_aliases;
             o.min_similarity = min_similarity;
             o.wordnet = wordnet;
             o.relative_step_cost = relative_step_cost;
             o.matching.max_relative_steps = max_relative_steps;
             o.matching.min_common_depth = min_common_depth;
             return std::make_unique<LabelMapper>(mo, wv, o);
           }),
           py::arg("model"), py::arg("vectors") = nullptr, py::arg("alias_files") = std::vector<std::string>{},
           py::arg("ai2thor_aliases") = false, py::arg("min_similarity") = LabelMapperOptions{}.min_similarity,
           py::arg("wordnet") = true, py::arg("relative_step_cost") = LabelMapperOptions{}.relative_step_cost,
           py::arg("max_relative_steps") = LabelMapperOptions{}.matching.max_relative_steps,
           py::arg("min_common_depth") = LabelMapperOptions{}.matching.min_common_depth, py::keep_alive<1, 2>(),
           py::keep_alive<1, 3>())
      .def(
          "map", [](const LabelMapper& lm, const std::string& label) { return mapping_dict(lm.map(label)); },
          py::arg("label"))
      .def(
          "map_target",
          [](const LabelMapper& lm, const std::string& label) { return mapping_dict(lm.map_target(label)); },
          py::arg("label"), "As map(), with WordNet's relatives too: for the object to find, not for detections.");
}

void bind_scene_graph(py::module_& m) {
  py::class_<SceneGraph>(m, "SceneGraph",
                         "The known objects (furniture, fixtures) and the detections so far, joined by distance.")
      .def(py::init([](float edge_distance_m) { return SceneGraph(SceneGraphOptions{edge_distance_m}); }),
           py::arg("edge_distance_m") = 1.0f)
      .def(
          "add",
          [](SceneGraph& s, const std::string& label, int category, std::array<float, 3> position, bool stationary,
             int parent, const std::string& key) {
            SceneObject o;
            o.label = label;
            o.category = category;
            o.position = vec3(position);
            o.stationary = stationary;
            o.parent = parent;
            o.key = key;
            return s.add(o);
          },
          py::arg("label"), py::arg("category"), py::arg("position"), py::arg("stationary") = false,
          py::arg("parent") = -1, py::arg("key") = "",
          "Adds an object and returns its id. key: the map's stable name for a piece of furniture (for memory).")
      .def("__len__", &SceneGraph::size)
      .def("label", [](const SceneGraph& s, int id) { return s.object(id).label; })
      .def_property_readonly("edges", &SceneGraph::edges);
}

void bind_search_session(py::module_& m) {
  py::class_<SearchSession>(m, "SearchSession",
                            "One search for one target: the next area to search, observations, the step budget.")
      .def(py::init([](const RuntimeModel& mo, const SceneGraph& scene, int target, int max_steps) {
             return std::make_unique<SearchSession>(mo, scene, target, SearchOptions{max_steps, 0});
           }),
           py::arg("model"), py::arg("scene"), py::arg("target"), py::arg("max_steps") = SearchOptions{}.max_steps,
           py::keep_alive<1, 2>())
      .def(
          "next_area",
          [](SearchSession& s, std::optional<std::vector<double>> cost) -> py::object {
            auto a = cost ? s.next_area(*cost) : s.next_area();
            if (!a) return py::none();
            return area_dict(s.scene(), *a);
          },
          py::arg("cost") = py::none(),
          "The next area to search (a dict), or None when the search is over. With cost (one number per scene object "
          "id: what getting there costs now), the area with the largest share / (cost + look cost).")
      .def(
          "observe",
          [](SearchSession& s, const std::vector<py::dict>& detections) {
            return s.observe(detections_of(detections));
          },
          py::arg("detections"))
      .def("record_steps", &SearchSession::record_steps, py::arg("steps"))
      .def("use_memory", &SearchSession::use_memory, py::arg("memory"), py::arg("target_label"), py::arg("day"),
           py::keep_alive<1, 2>(),
           "Rank by the home's memory too (the prior's shares as Dirichlet pseudo-counts) and record what this search "
           "sees.")
      .def(
          "memory_records",
          [](const SearchSession& s) {
            py::list out;
            for (const auto& r : s.memory_records()) out.append(record_dict(r));
            return out;
          },
          "What this search saw, as memory records (finds and misses).")
      .def_property_readonly("found", &SearchSession::found)
      .def_property_readonly("done", &SearchSession::done)
      .def_property_readonly("steps", &SearchSession::steps)
      .def_property_readonly("visited", &SearchSession::visited)
      .def("ranking", [](const SearchSession& s) {
        py::list out;
        for (const auto& r : s.ranking()) out.append(area_dict(s.scene(), r));
        return out;
      });
}

}  // namespace

namespace {

std::optional<std::array<float, 3>> optional_vec3(const py::dict& d, const char* k) {
  if (!d.contains(k) || d[k].is_none()) return std::nullopt;
  return d[k].cast<std::array<float, 3>>();
}

KnownObject known_object(const py::dict& d) {
  KnownObject k;
  k.label = d["label"].cast<std::string>();
  k.category = d.contains("category") ? d["category"].cast<int>() : -1;
  k.position = vec3(d["position"].cast<std::array<float, 3>>());
  const auto lo = optional_vec3(d, "box_min"), hi = optional_vec3(d, "box_max");
  if (lo.has_value() != hi.has_value()) throw Error("known object " + k.label + ": give both box_min and box_max");
  if (lo) k.box = Box3{vec3(*lo), vec3(*hi)};
  k.key = d.contains("key") ? d["key"].cast<std::string>() : "";
  k.parent = d.contains("parent") ? d["parent"].cast<int>() : -1;
  k.room = d.contains("room") ? d["room"].cast<std::string>() : "";
  return k;
}

DetectorRates detector_rates(const std::optional<py::dict>& d) {
  DetectorRates r = DetectorProfile::kDefault;
  if (!d) return r;
  for (const auto& [key, value] : *d) {
    const std::string k = key.cast<std::string>();
    if (k == "true_positive")
      r.true_positive = value.cast<double>();
    else if (k == "false_positive")
      r.false_positive = value.cast<double>();
    else if (k == "range_m")
      r.range_m = value.cast<double>();
    else if (k == "hard_range")
      r.hard_range = value.cast<bool>();
    else
      throw Error("detector: unknown key \"" + k + "\" (expected true_positive, false_positive, range_m, hard_range)");
  }
  if (!(r.true_positive > 0 && r.true_positive <= 1 && r.false_positive >= 0 && r.false_positive < 1 && r.range_m > 0))
    throw Error("detector: true_positive in (0, 1], false_positive in [0, 1) and range_m > 0 expected");
  return r;
}

SearcherOptions searcher_options(const std::optional<py::dict>& d) {
  SearcherOptions o;
  if (d)
    for (const auto& [key, value] : *d) set_searcher_option(o, key.cast<std::string>(), value.cast<double>());
  return o;
}

py::dict decision_dict(const Searcher& s, const SearchDecision& d) {
  const auto c = s.map().grid().cell_center(d.goal.cell);
  py::dict out;
  out["phase"] = phase_name(d.phase);
  out["action"] = d.action ? py::object(py::str(action_name(*d.action))) : py::object(py::none());
  out["goal"] = py::make_tuple(c[0], c[1], d.goal.heading);
  out["area"] = d.area;
  out["confidence"] = d.confidence;
  return out;
}

void bind_grid(py::module_& m) {
  py::class_<OccupancyGrid>(m, "OccupancyGrid", "Where the robot can stand: cells 0 free, 1 occupied, 2 unknown.")
      .def(py::init([](double ox, double oz, double res, int w, int h, const std::vector<int>& cells) {
             if (cells.size() != static_cast<size_t>(w) * static_cast<size_t>(h))
               throw Error("OccupancyGrid: cells must hold width x height values");
             OccupancyGrid g(ox, oz, res, w, h);
             for (size_t i = 0; i < cells.size(); ++i) {
               if (cells[i] < 0 || cells[i] > 2) throw Error("OccupancyGrid: cell values are 0, 1 or 2");
               g.set({static_cast<int>(i % static_cast<size_t>(w)), static_cast<int>(i / static_cast<size_t>(w))},
                     static_cast<CellState>(cells[i]));
             }
             return g;
           }),
           py::arg("origin_x"), py::arg("origin_z"), py::arg("resolution"), py::arg("width"), py::arg("height"),
           py::arg("cells"))
      .def_property_readonly("width", &OccupancyGrid::width)
      .def_property_readonly("height", &OccupancyGrid::height)
      .def_property_readonly("resolution", &OccupancyGrid::resolution);
  m.def(
      "load_thor_reachable", [](const std::string& p) { return load_thor_reachable(p); }, py::arg("path"),
      "An AI2-THOR reachable-positions file as a grid.");
  m.def(
      "load_ros_map", [](const std::string& p) { return load_ros_map(p); }, py::arg("yaml_path"),
      "A ROS map_server map (YAML and its image) as a grid.");
  m.def(
      "detector_rates",
      [](const std::string& profile, const std::string& room_type, const std::string& cls) {
        const DetectorRates r = DetectorProfile::load(profile).get(room_type, cls);
        py::dict d;
        d["true_positive"] = r.true_positive, d["false_positive"] = r.false_positive, d["range_m"] = r.range_m;
        d["hard_range"] = r.hard_range;
        return d;
      },
      py::arg("profile"), py::arg("room_type"), py::arg("cls"),
      "A class's rates from a detector profile (CSV: class, TP_rate, FP_rate, dist[, scene_type]).");
}

void bind_room_prior(py::module_& m) {
  py::class_<RoomPrior>(m, "RoomPrior",
                        "P(room | target) from word vectors: which room of a home the target is likely in.")
      .def(py::init([](const RuntimeModel& mo, const models::WordVectors& wv, double sharpness, double context) {
             RoomPriorOptions o;
             o.sharpness = sharpness;
             o.context_weight = context;
             return std::make_unique<RoomPrior>(wv, mo.vocabulary(), o);
           }),
           py::arg("model"), py::arg("vectors"), py::arg("sharpness") = RoomPriorOptions{}.sharpness,
           py::arg("context_weight") = RoomPriorOptions{}.context_weight, py::keep_alive<1, 3>())
      .def(
          "shares",
          [](const RoomPrior& r, const std::string& target,
             const std::vector<std::pair<std::string, std::vector<std::string>>>& rooms) {
            std::vector<MapRoom> map;
            for (const auto& [name, furniture] : rooms) map.push_back({name, furniture});
            return r.shares(target, map);
          },
          py::arg("target"), py::arg("rooms"), "rooms: (name, [furniture types]) pairs; returns P(room | target) each");
}

void bind_prior(py::module_& m) {
  m.def(
      "prior",
      [](const RuntimeModel& mo, const LabelMapper& mapper, const std::string& target, const py::list& receptacles,
         const std::string& room, const RoomPrior* rooms) {
        serve::PriorQuery q{target, {}};
        for (const py::handle& r : receptacles) {
          if (py::isinstance<py::str>(r))
            q.receptacles.push_back({r.cast<std::string>(), room});
          else if (py::isinstance<py::tuple>(r) && py::len(r) == 2)
            q.receptacles.push_back({r[py::int_(0)].cast<std::string>(), r[py::int_(1)].cast<std::string>()});
          else
            throw Error("prior: each receptacle must be a label or a (label, room) pair");
        }
        const std::string answer = serve::prior_answer_json(mo, mapper, rooms, q);
        return py::module_::import("json").attr("loads")(answer);
      },
      py::arg("model"), py::arg("mapper"), py::arg("target"), py::arg("receptacles"), py::arg("room") = "",
      py::arg("rooms") = nullptr,
      "The learned prior alone, as `gnnav prior` and serve's \"prior\" answer: {target, ranking (best first, with "
      "share, probability, because), unmapped}. receptacles: labels or (label, room) pairs; rooms: a RoomPrior.");
}

void bind_searcher(py::module_& m) {
  m.def(
      "searcher_options",
      [] {
        py::dict out;
        for (const auto& o : searcher_option_table()) out[o.name] = py::make_tuple(o.value, o.help);
        return out;
      },
      "Every searcher option: name -> (the library's default, what it means).");
  py::class_<Searcher>(m, "Searcher", "The searcher the robot runs: one step() per frame, the next action and goal.")
      .def(
          py::init([](const RuntimeModel& mo, const OccupancyGrid& grid, const std::vector<py::dict>& known, int target,
                      const std::string& label, std::optional<py::dict> detector, std::optional<py::dict> options,
                      const RoomPrior* rooms, const std::vector<int>& walls) {
            std::vector<KnownObject> k;
            for (const auto& d : known) k.push_back(known_object(d));
            const SearcherOptions o = searcher_options(options);
            auto map = std::make_shared<const SearchMap>(grid, std::move(k), detector_rates(detector), o.map,
                                                         std::vector<char>(walls.begin(), walls.end()));
            return make_model_searcher(mo, std::move(map), target, label, o, rooms);
          }),
          py::arg("model"), py::arg("grid"), py::arg("known"), py::arg("target"), py::arg("target_label"),
          py::arg("detector") = py::none(), py::arg("options") = py::none(), py::arg("rooms") = nullptr,
          py::arg("walls") = std::vector<int>{}, py::keep_alive<1, 2>(), py::keep_alive<1, 9>(),
          "known: dicts of label, category, position and optionally box_min/box_max, key, parent and room (the "
          "room of the home it stands in); rooms: a RoomPrior, to weigh the rooms the known objects name; walls: one 0 "
          "or 1 per grid cell, a home's walls (they block sight)")
      .def(
          "step",
          [](Searcher& s, std::array<double, 3> pose, const std::vector<py::dict>& detections) {
            const OccupancyGrid& g = s.map().grid();
            const Pose p{g.world_to_cell(pose[0], pose[1]), static_cast<int>(pose[2])};
            if (!g.contains(p.cell) || pose[2] < 0 || pose[2] > 7) throw Error("step: the pose is off the map");
            return decision_dict(s, s.step(p, detections_of(detections)));
          },
          py::arg("pose"), py::arg("detections") = std::vector<py::dict>{},
          "One frame: the pose (x, z, heading 0-7) and the detections; returns the decision.")
      .def_property_readonly("steps", &Searcher::steps)
      .def_property_readonly("found", &Searcher::found)
      .def_property_readonly("visited", &Searcher::visited)
      .def_property_readonly("options", [](const Searcher& s) {
        py::dict out;
        for (const auto& o : searcher_option_table(s.options())) out[o.name] = o.value;
        return out;
      });
}

}  // namespace

PYBIND11_MODULE(gnnav, m) {
  m.doc() =
      "gnnav runtime: rank where a target object is likely to be, and drive the search.\n\n"
      "Model loads a link-prediction model; SceneGraph holds the known furniture and what was seen; "
      "SearchSession ranks the areas; Searcher runs the whole search the robot runs, frame by frame; "
      "LabelMapper maps detector labels onto the "
      "model's categories; HomeMemory remembers where this home keeps things.";
  m.attr("__version__") = gnnav::kVersion;
  py::register_exception<Error>(m, "Error", PyExc_RuntimeError);

  // The order matters: a signature names a class by its Python name only if it is registered by then.
  bind_model(m);
  bind_word_vectors(m);
  bind_label_mapper(m);
  bind_scene_graph(m);
  bind_home_memory(m);
  bind_search_session(m);
  bind_grid(m);
  bind_room_prior(m);
  bind_prior(m);
  bind_searcher(m);
}
