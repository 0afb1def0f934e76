#include "gnnav/eval/search_benchmark.h"

#include <simdjson.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>
#include <thread>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/common/progress.h"
#include "gnnav/eval/cos_pomdp_agent.h"
#include "gnnav/eval/correlation.h"
#include "gnnav/eval/greedy_nbv_agent.h"
#include "gnnav/eval/search_agents.h"
#include "gnnav/eval/thor_links.h"
#include "gnnav/runtime/label_mapper.h"
#include "gnnav/runtime/search_picture.h"

namespace gnnav::eval {
namespace fs = std::filesystem;

const std::vector<std::string>& search_methods() {
  static const std::vector<std::string> m = {"gnn", "random", "greedy", "target-pomdp", "cos-pomdp", "cos-pomdp-est"};
  return m;
}

namespace {

struct RoomClasses {
  std::vector<std::string> target, corr;
};

std::map<std::string, RoomClasses> load_object_classes(const fs::path& path) {
  simdjson::dom::parser parser;
  simdjson::dom::element doc;
  const std::string text = read_whole_file(path);
  if (auto err = parser.parse(text).get(doc)) throw Error(path.string() + ": " + simdjson::error_message(err));
  std::map<std::string, RoomClasses> out;
  simdjson::dom::object rooms;
  if (doc.get(rooms)) throw Error(path.string() + ": expected an object of room types");
  for (auto [room, v] : rooms) {
    RoomClasses rc;
    for (const char* key : {"target", "corr"}) {
      simdjson::dom::array a;
      if (v[key].get(a)) throw Error(path.string() + ": room type " + std::string(room) + ": expected an array \"" + key + "\"");
      for (auto e : a) {
        std::string_view s;
        if (e.get(s)) throw Error(path.string() + ": room type " + std::string(room) + ": expected class names in \"" + key + "\"");
        (std::string(key) == "target" ? rc.target : rc.corr).emplace_back(s);
      }
    }
    out[std::string(room)] = std::move(rc);
  }
  return out;
}

std::vector<int> floorplans_of(const std::string& set) {
  std::vector<int> out;
  int lo = 0, hi = 0;
  if (set == "cos21-30") lo = 21, hi = 30;
  else if (set == "all1-30") lo = 1, hi = 30;
  else throw Error("eval search: unknown episode set \"" + set + "\" (expected cos21-30 or all1-30)");
  for (int base : {0, 200, 300, 400})
    for (int n = lo; n <= hi; ++n) out.push_back(base + n);
  return out;
}

MethodScore score_of(const std::vector<const EpisodeResult*>& rs) {
  MethodScore s;
  s.episodes = static_cast<int>(rs.size());
  if (rs.empty()) return s;
  double sr = 0, spl = 0, spl2 = 0;
  for (const auto* r : rs) sr += r->success, spl += r->spl, spl2 += r->spl * r->spl;
  const double n = static_cast<double>(rs.size());
  s.success_rate = sr / n;
  s.spl = spl / n;
  // 95% intervals of the means (normal approximation, as COS-POMDP reports them).
  s.success_rate_ci95 = 1.96 * std::sqrt(s.success_rate * (1 - s.success_rate) / n);
  const double var = n > 1 ? std::max(0.0, (spl2 - n * s.spl * s.spl) / (n - 1)) : 0.0;
  s.spl_ci95 = 1.96 * std::sqrt(var / n);
  return s;
}

}  // namespace

runtime::SearchPicture episode_picture(const SearchWorld& w, const Episode& e, const std::string& method, const EpisodeResult& r,
                                       const GnnAgent* agent) {
  runtime::SearchPicture pic;
  pic.path = r.path;
  std::map<int, size_t> at;  // THOR object -> picture object
  for (size_t i = 0; i < w.scene().objects.size(); ++i) {
    const auto& o = w.scene().objects[i];
    if (!o.stationary() || o.type == "Floor") continue;
    at[static_cast<int>(i)] = pic.objects.size();
    pic.objects.push_back({w.cell_of(static_cast<int>(i)), o.type, -1, 0, 0});
  }
  if (agent) {
    int rank = 0;
    for (const auto& ra : agent->first_ranking())
      if (auto it = at.find(ra.object); it != at.end()) {
        pic.objects[it->second].probability = ra.probability;
        pic.objects[it->second].rank = ++rank;
      }
    for (size_t v = 0; v < agent->visited().size(); ++v)
      if (auto it = at.find(agent->visited()[v]); it != at.end() && pic.objects[it->second].visit == 0)
        pic.objects[it->second].visit = static_cast<int>(v) + 1;
  }
  for (int o : w.objects_of_type(e.target)) pic.targets.push_back(w.cell_of(o));
  char title[256];
  std::snprintf(title, sizeof title, "%s %s, %s: %s, %d steps, SPL %.2f", e.scene.c_str(), e.target.c_str(), method.c_str(),
                r.success ? "success" : "failure", r.steps, r.spl);
  pic.title = title;
  return pic;
}

SearchBenchmarkReport run_search_benchmark(const runtime::RuntimeModel& model, const std::string& data_dir, const SearchBenchmarkOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  SearchBenchmarkReport report;
  report.options = options;
  for (const auto& m : options.methods)
    if (std::find(search_methods().begin(), search_methods().end(), m) == search_methods().end())
      throw Error("eval search: unknown method \"" + m + "\"");
  if (options.starts < 1 || options.max_steps < 1) throw Error("eval search: --starts and --max-steps must be at least 1");
  const fs::path data(data_dir);
  const DetectorParams params = DetectorParams::load(data / "cos_pomdp" / "detector_params.csv");
  const auto classes = load_object_classes(data / "cos_pomdp" / "object_classes.json");

  // The worlds, and the model category of every type (mapped once, before any thread starts).
  runtime::LabelMapperOptions lo;
  lo.ai2thor_aliases = true;
  const runtime::LabelMapper mapper(model, nullptr, lo);
  CategoryOf categories;
  std::vector<std::unique_ptr<SearchWorld>> worlds;
  std::vector<std::unique_ptr<DetectorSimulator>> detectors;
  std::vector<Episode> episodes;
  // Floorplans 1-20 of each room type, for the estimated correlations (cos-pomdp-est).
  std::map<std::string, std::vector<std::pair<std::string, ThorScene>>> training_scenes;
  for (int base : {0, 200, 300, 400})
    for (int n = 1; n <= 20; ++n) {
      const std::string name = "FloorPlan" + std::to_string(base + n);
      training_scenes[room_type_of(name)].emplace_back(name, load_thor_scene(data / "scenes" / (name + ".json")));
    }
  for (int n : floorplans_of(options.set)) {
    const std::string name = "FloorPlan" + std::to_string(n);
    const ThorScene scene = load_thor_scene(data / "scenes" / (name + ".json"));
    const auto grid = runtime::load_thor_reachable(data / "reachable" / (name + ".json"));
    worlds.push_back(std::make_unique<SearchWorld>(scene, grid));
    const SearchWorld& w = *worlds.back();
    for (const auto& o : w.scene().objects)
      if (!categories.count(o.type)) categories[o.type] = mapper.map(o.type).category;
    const auto rc = classes.find(w.room_type());
    std::vector<std::string> fp_classes;
    std::vector<std::string> targets;
    if (rc != classes.end()) {
      fp_classes = rc->second.target;
      fp_classes.insert(fp_classes.end(), rc->second.corr.begin(), rc->second.corr.end());
    }
    if (options.set == "cos21-30") {
      if (rc != classes.end()) targets = rc->second.target;
    } else {
      std::set<std::string> t;
      for (const auto& o : w.scene().objects)
        if (o.pickupable) t.insert(o.type);
      targets.assign(t.begin(), t.end());
    }
    detectors.push_back(std::make_unique<DetectorSimulator>(w, params, options.ideal_detection, fp_classes));
    for (const auto& target : targets) {
      const auto instances = w.objects_of_type(target);
      if (instances.empty()) continue;
      ++report.pairs;
      if (std::all_of(instances.begin(), instances.end(), [&](int o) { return w.hidden(o); })) {
        ++report.skipped_hidden;
        continue;
      }
      if (categories[target] < 0) {
        ++report.skipped_unmapped;
        continue;
      }
      int made = 0;
      for (int k = 0; k < options.starts; ++k)
        if (auto e = draw_episode(w, static_cast<int>(worlds.size()) - 1, target, options.seed ^ fnv1a64(name + "/" + target + "/" + std::to_string(k)))) {
          episodes.push_back(*e);
          ++made;
        }
      if (made == 0) ++report.skipped_unreachable;
    }
  }

  // Every (episode, method) job, run on a small thread pool; results land in job order.
  const size_t jobs = episodes.size() * options.methods.size();
  report.records.resize(jobs);
  std::atomic<size_t> next{0}, finished{0};
  std::mutex error_mutex;
  std::string first_error;
  auto worker = [&] {
    for (size_t j; (j = next.fetch_add(1)) < jobs;) {
      const Episode& e = episodes[j / options.methods.size()];
      const std::string& method = options.methods[j % options.methods.size()];
      const SearchWorld& w = *worlds[static_cast<size_t>(e.world)];
      try {
        std::unique_ptr<SearchAgent> agent;
        // What the model-based baselines know: the detector's rates for the classes, and the
        // correlations with the room type's correlated classes, measured in this floorplan
        // ("correct") or pooled over floorplans 1-20 of its room type, leaving this one out
        // ("est").
        auto detection = [&](const std::string& cls) {
          ClassDetection d = params.get(w.room_type(), cls);
          if (options.ideal_detection) d.true_positive = 0.99, d.false_positive = 0.001;
          return d;
        };
        auto correlated = [&](bool estimated) {
          std::vector<TargetBelief::Correlated> out;
          const auto rc = classes.find(w.room_type());
          if (rc == classes.end()) return out;
          std::vector<const ThorScene*> scenes;
          if (estimated) {
            for (const auto& [name, sc] : training_scenes.at(w.room_type()))
              if (name != e.scene) scenes.push_back(&sc);
          } else {
            scenes.push_back(&w.scene());
          }
          for (const auto& cls : rc->second.corr) {
            if (cls == e.target) continue;
            if (const auto mu = mean_instance_distance(scenes, e.target, cls)) out.push_back({Correlation{cls, *mu}, detection(cls)});
          }
          return out;
        };
        if (method == "gnn") agent = std::make_unique<GnnAgent>(w, model, categories, e.target, e.seed);
        else if (method == "random") agent = std::make_unique<RandomAgent>(w, e.target, e.seed);
        else if (method == "greedy") agent = std::make_unique<GreedyNbvAgent>(w, e.target, detection(e.target), correlated(false), e.seed);
        else if (method == "target-pomdp") agent = std::make_unique<CosPomdpAgent>(w, e.target, detection(e.target), std::vector<TargetBelief::Correlated>{}, e.seed);
        else if (method == "cos-pomdp") agent = std::make_unique<CosPomdpAgent>(w, e.target, detection(e.target), correlated(false), e.seed);
        else agent = std::make_unique<CosPomdpAgent>(w, e.target, detection(e.target), correlated(true), e.seed);
        report.records[j] = {e, method, run_episode(w, e, *agent, *detectors[static_cast<size_t>(e.world)], options.max_steps)};
      } catch (const std::exception& ex) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (first_error.empty()) first_error = e.scene + " " + e.target + " (" + method + "): " + ex.what();
      }
      ++finished;
    }
  };
  const unsigned threads = options.threads > 0 ? static_cast<unsigned>(options.threads) : std::max(1u, std::thread::hardware_concurrency());
  ProgressBar bar("episodes", jobs, ProgressBar::Unit::kItems, "episodes");
  if (!options.progress) bar.set_enabled(false);
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  while (finished.load() < jobs && first_error.empty()) {
    bar.update(finished.load());
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (auto& t : pool) t.join();
  bar.update(finished.load());
  bar.finish();
  if (!first_error.empty()) throw Error("eval search: " + first_error);

  for (const auto& method : options.methods)
    for (const auto& room : room_types()) {
      std::vector<const EpisodeResult*> rs;
      for (const auto& r : report.records)
        if (r.method == method && r.episode.room_type == room) rs.push_back(&r.result);
      report.scores[method][room] = score_of(rs);
    }

  if (!options.png_dir.empty()) {
    fs::create_directories(options.png_dir);
    std::set<std::pair<std::string, std::string>> drawn;
    for (const auto& r : report.records) {
      if (!drawn.insert({r.method, r.episode.room_type}).second) continue;
      const SearchWorld& w = *worlds[static_cast<size_t>(r.episode.world)];
      std::optional<GnnAgent> agent;
      if (r.method == "gnn") {
        // Re-run the episode to recover the agent's ranking and visits (episodes are deterministic).
        agent.emplace(w, model, categories, r.episode.target, r.episode.seed);
        run_episode(w, r.episode, *agent, *detectors[static_cast<size_t>(r.episode.world)], options.max_steps);
      }
      const auto pic = episode_picture(w, r.episode, r.method, r.result, agent ? &*agent : nullptr);
      runtime::write_search_png(fs::path(options.png_dir) / (r.episode.room_type + "_" + r.method + ".png"), w.grid(), pic);
    }
  }
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

std::string search_benchmark_json(const SearchBenchmarkReport& r) {
  JsonWriter j;
  j.begin_object();
  j.key("settings").begin_object().field("set", r.options.set).field("starts", r.options.starts).field("max_steps", r.options.max_steps);
  j.field("ideal_detection", r.options.ideal_detection).field("success_distance_m", 1.0).field("fov_deg", 90.0);
  j.key("methods").begin_array();
  for (const auto& m : r.options.methods) j.value(m);
  j.end_array().end_object();
  j.field("seed", r.options.seed);
  j.key("methods").begin_object();
  for (const auto& [method, rooms] : r.scores) {
    j.key(method).begin_object();
    for (const auto& [room, s] : rooms)
      j.key(room).begin_object().field("success_rate", s.success_rate).field("success_rate_ci95", s.success_rate_ci95).field("spl", s.spl)
          .field("spl_ci95", s.spl_ci95).field("episodes", s.episodes).end_object();
    j.end_object();
  }
  j.end_object();
  j.field("pairs", r.pairs).field("skipped_hidden", r.skipped_hidden).field("skipped_unreachable", r.skipped_unreachable);
  j.field("skipped_unmapped", r.skipped_unmapped).field("seconds", r.seconds);
  j.key("episodes").begin_array();
  for (const auto& e : r.records) {
    j.begin_object().field("scene", e.episode.scene).field("target", e.episode.target).field("method", e.method);
    j.key("start").begin_array().value(e.episode.start.cell.col).value(e.episode.start.cell.row).value(e.episode.start.heading).end_array();
    j.field("seed", e.episode.seed).field("shortest_m", e.episode.shortest_m).field("success", e.result.success).field("done", e.result.done);
    j.field("steps", e.result.steps).field("path_m", e.result.path_m).field("spl", e.result.spl).end_object();
  }
  j.end_array().end_object();
  return j.str() + "\n";
}

std::string search_benchmark_markdown(const SearchBenchmarkReport& r) {
  std::string out = "# Object search: success rate and SPL per room type (%, with 95% intervals)\n\n";
  char line[256];
  std::snprintf(line, sizeof line, "Set %s, %d start poses per (floorplan, target), %d actions at most, %s detection, seed %llu.\n\n",
                r.options.set.c_str(), r.options.starts, r.options.max_steps, r.options.ideal_detection ? "ideal" : "noisy (COS-POMDP's detector rates)",
                static_cast<unsigned long long>(r.options.seed));
  out += line;
  out += "| method |";
  const char* names[] = {"Kitchen", "Living room", "Bedroom", "Bathroom"};
  for (const char* n : names) out += std::string(" ") + n + " SPL | " + n + " SR |";
  out += "\n| --- |";
  for (int i = 0; i < 8; ++i) out += " --- |";
  out += "\n";
  for (const auto& method : r.options.methods) {
    out += "| " + method + " |";
    for (const auto& room : {"kitchen", "living_room", "bedroom", "bathroom"}) {
      const auto it = r.scores.at(method).find(room);
      const MethodScore s = it == r.scores.at(method).end() ? MethodScore{} : it->second;
      std::snprintf(line, sizeof line, " %.2f ± %.2f | %.2f ± %.2f |", 100 * s.spl, 100 * s.spl_ci95, 100 * s.success_rate, 100 * s.success_rate_ci95);
      out += line;
    }
    out += "\n";
  }
  out += "\nEpisodes per room type:";
  for (const auto& room : room_types()) {
    const auto& m = r.scores.begin()->second;
    const auto it = m.find(room);
    std::snprintf(line, sizeof line, " %s %d;", room.c_str(), it == m.end() ? 0 : it->second.episodes);
    out += line;
  }
  std::snprintf(line, sizeof line, " (floorplan, target) pairs %d, skipped: %d target inside closed containers only, %d unreachable, %d not in the model. %.1f s.\n",
                r.pairs, r.skipped_hidden, r.skipped_unreachable, r.skipped_unmapped, r.seconds);
  out += line;
  return out;
}

}  // namespace gnnav::eval
