// Python bindings of the runtime (pybind11): what a Python robot stack (Stretch's is) needs to
// load a model, describe the room, map detector labels and drive a search.
//
//   import gnnav
//   model = gnnav.Model("model.safetensors")
//   scene = gnnav.SceneGraph()
//   scene.add("countertop", model.category("countertop"), (1.0, 0.9, 2.0), stationary=True)
//   session = gnnav.SearchSession(model, scene, model.category("knife"), max_steps=100)
//   area = session.next_area()        # {"object": id, "label": ..., "probability": ..., "share": ..., "because":
//   [...]} area = session.next_area(cost=[...])  # by share / (cost + look cost), cost per object id
//   session.record_steps(12)
//   session.observe([{"label": "knife", "category": ..., "position": (1.1, 0.95, 2.0)}])
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <optional>
#include <vector>

#include "gnnav/common/error.h"
#include "gnnav/runtime/home_memory_file.h"
#include "gnnav/runtime/label_mapper.h"
#include "gnnav/runtime/search_session.h"

namespace py = pybind11;
using namespace gnnav;
using namespace gnnav::runtime;

namespace {

Eigen::Vector3f vec3(const std::array<float, 3>& p) { return {p[0], p[1], p[2]}; }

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

void bind_label_mapper(py::module_& m) {
  py::class_<LabelMapper>(
      m, "LabelMapper",
      "Maps detector labels onto the model's categories (exact, normalised, aliases, WordNet, GloVe).")
      .def(py::init([](const RuntimeModel& mo, const models::WordVectors* wv, std::vector<std::string> aliases) {
             LabelMapperOptions o;
             o.alias_files = std::move(aliases);
             return std::make_unique<LabelMapper>(mo, wv, o);
           }),
           py::arg("model"), py::arg("vectors") = nullptr, py::arg("alias_files") = std::vector<std::string>{},
           py::keep_alive<1, 2>(), py::keep_alive<1, 3>())
      .def(
          "map",
          [](const LabelMapper& lm, const std::string& label) {
            const LabelMapping r = lm.map(label);
            py::dict d;
            d["label"] = r.label;
            d["category"] = r.category;
            d["category_name"] = r.category_name;
            d["how"] = mapping_name(r.how);
            d["similarity"] = r.similarity;
            return d;
          },
          py::arg("label"));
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
           py::arg("model"), py::arg("scene"), py::arg("target"), py::arg("max_steps") = 100, py::keep_alive<1, 2>())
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
            return s.observe(ds);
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

PYBIND11_MODULE(gnnav, m) {
  m.doc() =
      "gnnav runtime: rank where a target object is likely to be, and drive the search.\n\n"
      "Model loads a link-prediction model; SceneGraph holds the known furniture and what was seen; "
      "SearchSession ranks the areas and follows the search; LabelMapper maps detector labels onto the "
      "model's categories; HomeMemory remembers where this home keeps things.";
  m.attr("__version__") = GNNAV_VERSION;
  py::register_exception<Error>(m, "Error", PyExc_RuntimeError);

  // The order matters: a signature names a class by its Python name only if it is registered by then.
  bind_model(m);
  bind_word_vectors(m);
  bind_label_mapper(m);
  bind_scene_graph(m);
  bind_home_memory(m);
  bind_search_session(m);
}
