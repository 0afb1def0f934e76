#include "gnnav/eval/search_benchmark.h"

#include <simdjson.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/common/progress.h"
#include "gnnav/eval/benchmark_context.h"
#include "gnnav/eval/correlation.h"
#include "gnnav/eval/cos_pomdp_agent.h"
#include "gnnav/eval/greedy_nbv_agent.h"
#include "gnnav/sim/floorplans.h"
#include "gnnav/sim/home_world.h"
#include "gnnav/sim/thor_links.h"

namespace gnnav::eval {
namespace fs = std::filesystem;

const std::vector<std::string>& search_methods() {
  static const std::vector<std::string> m = [] {
    std::vector<std::string> out = area_priors();
    for (const char* b : {"random", "greedy", "target-pomdp", "cos-pomdp", "cos-pomdp-est"}) out.emplace_back(b);
    return out;
  }();
  return m;
}

namespace {

using RoomClasses = CosClasses;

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
      if (v[key].get(a))
        throw Error(path.string() + ": room type " + std::string(room) + ": expected an array \"" + key + "\"");
      for (auto e : a) {
        std::string_view s;
        if (e.get(s))
          throw Error(path.string() + ": room type " + std::string(room) + ": expected class names in \"" + key + "\"");
        (std::string(key) == "target" ? rc.target : rc.corr).emplace_back(s);
      }
    }
    out[std::string(room)] = std::move(rc);
  }
  return out;
}

bool is_area_method(const std::string& m) {
  return std::find(area_priors().begin(), area_priors().end(), m) != area_priors().end();
}

// Everything the episodes share, built before any thread starts.
struct Bench {
  const runtime::RuntimeModel& model;
  fs::path data;
  SearchBenchmarkOptions options;
  runtime::DetectorProfile params;
  std::map<std::string, RoomClasses> classes;
  BenchmarkContext cx;
  std::vector<std::unique_ptr<sim::SearchWorld>> worlds;
  std::vector<std::unique_ptr<sim::DetectorSimulator>> detectors;
  std::vector<TypeScores> in_domain;  // per world: its room type's table, its own floorplan left out
  // In a home, per world and room type: that room's table, the home's own floorplan left out.
  std::vector<std::map<std::string, TypeScores>> in_domain_rooms;
  std::vector<sim::Episode> episodes;
  // The searcher's map per (world, target), shared by every episode and prior there: made once,
  // on first use, under the lock.
  mutable std::mutex maps_mutex;
  mutable std::map<std::pair<int, std::string>, std::shared_ptr<const runtime::SearchMap>> maps;
};

runtime::DetectorRates told_rates(const Bench& b, const sim::SearchWorld& w, const std::string& cls) {
  return sim::told_rates(b.params, w.room_type(), cls, b.options.ideal_detection);
}

std::shared_ptr<const runtime::SearchMap> search_map(const Bench& b, const sim::Episode& e) {
  std::lock_guard<std::mutex> lock(b.maps_mutex);
  auto& m = b.maps[{e.world, e.target}];
  if (!m) {
    const sim::SearchWorld& w = *b.worlds[static_cast<size_t>(e.world)];
    m = sim::make_search_map(w, sim::known_objects(w.scene(), e.target, b.cx.categories), b.cx.categories,
                             told_rates(b, w, e.target), b.options.searcher.map);
  }
  return m;
}

void validate(const SearchBenchmarkOptions& o) {
  for (const auto& m : o.methods)
    if (std::find(search_methods().begin(), search_methods().end(), m) == search_methods().end())
      throw Error("eval search: unknown method \"" + m + "\"");
  if (o.starts < 1) throw Error("eval search: --starts must be at least 1");
  if (o.confirmations < 0) throw Error("eval search: --confirm must be 0 (no guard) or a number of sightings");
  if (o.bootstrap < 100) throw Error("eval search: --bootstrap must be at least 100 resamples");
  o.searcher.validate();
}

bool in_homes(const Bench& b) { return !b.options.homes.empty(); }

bool every_pickupable(const Bench& b) {
  return in_homes(b) ? !sim::parse_home_set(b.options.homes).cos_targets
                     : !sim::parse_episode_set(b.options.set).cos_targets;
}

void load_worlds(Bench& b) {
  std::vector<const sim::ThorScene*> scenes;
  std::vector<int> homes;
  if (in_homes(b)) {
    homes = sim::parse_home_set(b.options.homes).homes;
    for (int n : homes) {
      b.worlds.push_back(std::make_unique<sim::SearchWorld>(sim::make_home_world(sim::load_home(b.data, n))));
      scenes.push_back(&b.worlds.back()->scene());
    }
  }
  for (int n : in_homes(b) ? std::vector<int>{} : sim::parse_episode_set(b.options.set).floorplans) {
    const std::string name = "FloorPlan" + std::to_string(n);
    const auto grid = runtime::load_thor_reachable(b.data / "reachable" / (name + ".json"));
    b.worlds.push_back(std::make_unique<sim::SearchWorld>(sim::load_floorplan(b.data, n), grid));
    scenes.push_back(&b.worlds.back()->scene());
  }
  BenchmarkContextOptions co;
  co.vectors = b.options.vectors;
  co.room_vectors = b.options.room_vectors;
  co.rooms = b.options.rooms;
  co.counts = b.options.counts;
  auto wants = [&](const char* m) {
    return std::find(b.options.methods.begin(), b.options.methods.end(), m) != b.options.methods.end();
  };
  co.vg_counts = wants("vg-count");
  co.support_counts = b.options.support_counts;
  co.vg_support = wants("vg-support");
  co.training = wants("oracle") || wants("popular") || wants("cos-pomdp-est");
  b.cx = make_benchmark_context(b.model, b.data, scenes, co);
  for (size_t i = 0; i < b.worlds.size(); ++i) {
    const sim::SearchWorld& w = *b.worlds[i];
    b.detectors.push_back(std::make_unique<sim::DetectorSimulator>(w, b.params, b.options.ideal_detection,
                                                                   false_positive_classes(b.classes, w)));
    b.in_domain.push_back(b.cx.in_domain_for(w.scene()));
    std::map<std::string, TypeScores> rooms;
    if (in_homes(b))
      for (int plan : sim::home_floorplans(homes[i])) {
        const sim::ThorScene floorplan{"FloorPlan" + std::to_string(plan), {}};
        rooms[sim::room_type_of(floorplan.name)] = b.cx.in_domain_for(floorplan);
      }
    b.in_domain_rooms.push_back(std::move(rooms));
  }
}

// The in-domain table an episode's priors use: its world's, or in a home its target room's.
const TypeScores* in_domain_of(const Bench& b, const sim::Episode& e) {
  const auto& rooms = b.in_domain_rooms[static_cast<size_t>(e.world)];
  if (const auto it = rooms.find(e.room_type); it != rooms.end()) return &it->second;
  return &b.in_domain[static_cast<size_t>(e.world)];
}

std::vector<std::pair<std::string, std::string>> targets_of(const Bench& b, const sim::SearchWorld& w) {
  return episode_targets_by_room(b.classes, w, every_pickupable(b));
}

void draw_episodes(Bench& b, SearchBenchmarkReport& report) {
  std::set<std::string> unmapped, fixtures;
  for (size_t wi = 0; wi < b.worlds.size(); ++wi) {
    const sim::SearchWorld& w = *b.worlds[wi];
    for (const auto& [target, target_room] : targets_of(b, w)) {
      const auto instances = w.objects_of_type(target);
      if (instances.empty()) continue;
      ++report.pairs;
      if (std::all_of(instances.begin(), instances.end(),
                      [&](int o) { return sim::is_stationary(w.scene().objects[static_cast<size_t>(o)]); }))
        fixtures.insert(target);
      if (std::all_of(instances.begin(), instances.end(), [&](int o) { return w.hidden(o); })) {
        ++report.skipped_hidden;
        continue;
      }
      if (b.cx.categories[target] < 0) {
        ++report.skipped_unmapped;
        unmapped.insert(w.scene().name + " " + target);
        continue;
      }
      int made = 0;
      for (int k = 0; k < b.options.starts; ++k)
        if (auto e =
                sim::draw_episode(w, static_cast<int>(wi), target,
                                  b.options.seed ^ fnv1a64(w.scene().name + "/" + target + "/" + std::to_string(k)))) {
          e->room_type = target_room;  // a single room's own; in a home the target's room
          b.episodes.push_back(*e);
          ++made;
        }
      if (made == 0) ++report.skipped_unreachable;
    }
  }
  report.unmapped_targets.assign(unmapped.begin(), unmapped.end());
  report.fixture_targets.assign(fixtures.begin(), fixtures.end());
}

// What the model-based baselines know: the detector's rates for the classes, and the
// correlations with the room type's correlated classes, measured in this floorplan ("correct")
// or pooled over floorplans 1-20 of its room type, leaving this one out ("est").
std::vector<TargetBelief::Correlated> correlated_classes(const Bench& b, const sim::SearchWorld& w,
                                                         const sim::Episode& e, bool estimated) {
  std::vector<TargetBelief::Correlated> out;
  const auto rc = b.classes.find(e.room_type);  // the target's room type (a home's room)
  if (rc == b.classes.end()) return out;
  std::vector<const sim::ThorScene*> scenes;
  if (estimated) {
    for (const auto& s : b.cx.training)
      if (sim::room_type_of(s.name) == e.room_type && s.name != e.scene) scenes.push_back(&s);
  } else {
    scenes.push_back(&w.scene());
  }
  for (const auto& cls : rc->second.corr) {
    if (cls == e.target) continue;
    runtime::DetectorRates d = told_rates(b, w, cls);
    d.hard_range = false;  // the POMDPs' own model keeps its fan-far tail
    if (const auto mu = mean_instance_distance(scenes, e.target, cls)) out.push_back({Correlation{cls, *mu}, d});
  }
  return out;
}

std::unique_ptr<sim::SearchAgent> method_agent(const Bench& b, const sim::Episode& e, const std::string& method) {
  const sim::SearchWorld& w = *b.worlds[static_cast<size_t>(e.world)];
  if (is_area_method(method))
    return make_searcher_agent(method, b.cx.inputs(w, e.target, e.seed, e.start.cell, in_domain_of(b, e)),
                               b.options.searcher, told_rates(b, w, e.target), search_map(b, e));
  if (method == "random") return std::make_unique<RandomAgent>(w, e.target, e.seed);
  runtime::DetectorRates td = told_rates(b, w, e.target);
  td.hard_range = false;
  if (method == "greedy")
    return std::make_unique<GreedyNbvAgent>(w, e.target, td, correlated_classes(b, w, e, false), e.seed);
  if (method == "target-pomdp")
    return std::make_unique<CosPomdpAgent>(w, e.target, td, std::vector<TargetBelief::Correlated>{}, e.seed);
  return std::make_unique<CosPomdpAgent>(w, e.target, td, correlated_classes(b, w, e, method == "cos-pomdp-est"),
                                         e.seed);
}

// The method's agent, in the benchmark's guard if it has one.
std::unique_ptr<sim::SearchAgent> make_agent(const Bench& b, const sim::Episode& e, const std::string& method) {
  auto agent = method_agent(b, e, method);
  if (b.options.confirmations == 0) return agent;
  return std::make_unique<ConfirmationGuard>(*b.worlds[static_cast<size_t>(e.world)], std::move(agent), e.target,
                                             b.options.confirmations);
}

EpisodeRecord run_job(const Bench& b, const sim::Episode& e, const std::string& method) {
  const sim::SearchWorld& w = *b.worlds[static_cast<size_t>(e.world)];
  EpisodeRecord rec{e, method, {}, 0, false, false};
  const auto known = sim::known_objects(w.scene(), e.target, b.cx.categories);
  const auto& objects = w.scene().objects;
  rec.known_objects = static_cast<int>(known.size());
  for (int o : known) {
    const sim::ThorObject& k = objects[static_cast<size_t>(o)];
    rec.target_known = rec.target_known || sim::reveals_target(k, e.target, b.cx.categories);
    for (int t : w.objects_of_type(e.target))
      for (const auto& p : objects[static_cast<size_t>(t)].parents)
        rec.target_on_known = rec.target_on_known || (!w.hidden(t) && p == k.id);
  }
  auto agent = make_agent(b, e, method);
  rec.result = sim::run_episode(w, e, *agent, *b.detectors[static_cast<size_t>(e.world)], b.options.searcher.max_steps);
  return rec;
}

// Every (episode, method) job, on a small thread pool; results land in job order.
void run_jobs(const Bench& b, SearchBenchmarkReport& report) {
  const auto& methods = b.options.methods;
  const size_t jobs = b.episodes.size() * methods.size();
  report.records.resize(jobs);
  std::atomic<size_t> next{0}, finished{0};
  std::mutex error_mutex;
  std::string first_error;
  auto worker = [&] {
    for (size_t j; (j = next.fetch_add(1)) < jobs;) {
      const sim::Episode& e = b.episodes[j / methods.size()];
      const std::string& method = methods[j % methods.size()];
      try {
        report.records[j] = run_job(b, e, method);
      } catch (const std::exception& ex) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (first_error.empty()) first_error = e.scene + " " + e.target + " (" + method + "): " + ex.what();
      }
      ++finished;
    }
  };
  const unsigned threads = b.options.threads > 0 ? static_cast<unsigned>(b.options.threads)
                                                 : std::max(1u, std::thread::hardware_concurrency());
  ProgressBar bar("episodes", jobs, ProgressBar::Unit::kItems, "episodes");
  if (!b.options.progress) bar.set_enabled(false);
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  while (finished.load() < jobs) {
    bar.update(finished.load());
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (auto& t : pool) t.join();
  bar.update(finished.load());
  bar.finish();
  if (!first_error.empty()) throw Error("eval search: " + first_error);
}

}  // namespace

std::vector<std::pair<std::string, std::string>> episode_targets_by_room(
    const std::map<std::string, CosClasses>& classes, const sim::SearchWorld& world, bool every_pickupable) {
  std::vector<std::pair<std::string, std::string>> out;
  if (world.rooms().types.empty()) {
    for (const auto& t : episode_targets(classes, world, every_pickupable)) out.emplace_back(t, world.room_type());
    return out;
  }
  if (!every_pickupable) {
    for (const auto& room : sim::room_types())
      if (const auto rc = classes.find(room); rc != classes.end())
        for (const auto& t : rc->second.target) out.emplace_back(t, room);
    return out;
  }
  std::map<std::string, std::string> first_room;
  for (size_t i = 0; i < world.scene().objects.size(); ++i) {
    const auto& o = world.scene().objects[i];
    if (o.pickupable) first_room.emplace(o.type, world.room_type_of_object(static_cast<int>(i)));
  }
  for (const auto& [t, room] : first_room) out.emplace_back(t, room);
  return out;
}

std::vector<std::string> false_positive_classes(const std::map<std::string, CosClasses>& classes,
                                                const sim::SearchWorld& w) {
  std::vector<std::string> out;
  const bool home = !w.rooms().types.empty();
  for (const auto& room : home ? sim::room_types() : std::vector<std::string>{w.room_type()})
    if (const auto rc = classes.find(room); rc != classes.end())
      for (const auto* list : {&rc->second.target, &rc->second.corr})
        for (const auto& c : *list)
          if (std::find(out.begin(), out.end(), c) == out.end()) out.push_back(c);
  return out;
}

std::map<std::string, CosClasses> cos_classes(const std::filesystem::path& data) {
  return load_object_classes(data / "cos_pomdp" / "object_classes.json");
}

std::vector<std::string> episode_targets(const std::map<std::string, CosClasses>& classes,
                                         const sim::SearchWorld& world, bool every_pickupable) {
  if (!every_pickupable) {
    const auto rc = classes.find(world.room_type());
    return rc == classes.end() ? std::vector<std::string>{} : rc->second.target;
  }
  std::set<std::string> t;
  for (const auto& o : world.scene().objects)
    if (o.pickupable) t.insert(o.type);
  return {t.begin(), t.end()};
}

namespace {

void draw_pictures(const Bench& b, const SearchBenchmarkReport& report) {
  fs::create_directories(b.options.png_dir);
  std::set<std::pair<std::string, std::string>> drawn;
  for (const auto& r : report.records) {
    if (!drawn.insert({r.method, r.episode.room_type}).second) continue;
    const sim::SearchWorld& w = *b.worlds[static_cast<size_t>(r.episode.world)];
    // Re-run the episode to recover the searcher's ranking and visits (episodes are deterministic).
    auto agent = make_agent(b, r.episode, r.method);
    const SearcherAgent* area = nullptr;
    if (is_area_method(r.method)) {
      sim::run_episode(w, r.episode, *agent, *b.detectors[static_cast<size_t>(r.episode.world)],
                       b.options.searcher.max_steps);
      auto* guard = dynamic_cast<ConfirmationGuard*>(agent.get());
      area = dynamic_cast<const SearcherAgent*>(guard ? &guard->inner() : agent.get());
    }
    const auto known = sim::known_objects(w.scene(), r.episode.target, b.cx.categories);
    const auto pic = episode_picture(w, r.episode, r.method, r.result, known, area);
    runtime::write_search_png(fs::path(b.options.png_dir) / (r.episode.room_type + "_" + r.method + ".png"), w.grid(),
                              pic);
  }
}

}  // namespace

namespace {

// A home's rooms for the picture: each room's cells, labelled with its type and, for the
// product, the first ranking's share of the room (the prior's P(room | target), room_prior.h).
std::vector<runtime::SearchPicture::Region> room_regions(const sim::SearchWorld& w, const std::vector<int>& known,
                                                         const SearcherAgent* agent) {
  const sim::WorldRooms& rooms = w.rooms();
  std::vector<runtime::SearchPicture::Region> out(rooms.types.size());
  for (size_t i = 0; i < out.size(); ++i) out[i] = {sim::room_name(rooms.types[i]), {1 << 30, 1 << 30}, {-1, -1}};
  const int width = w.grid().width();
  for (size_t k = 0; k < rooms.of_cell.size(); ++k)
    if (const int r = rooms.of_cell[k]; r >= 0) {
      auto& g = out[static_cast<size_t>(r)];
      const int col = static_cast<int>(k) % width, row = static_cast<int>(k) / width;
      g.first = {std::min(g.first.col, col), std::min(g.first.row, row)};
      g.last = {std::max(g.last.col, col), std::max(g.last.row, row)};
    }
  if (agent && !out.empty()) {
    std::vector<double> share(out.size(), 0.0);
    for (const auto& ra : agent->searcher().first_ranking())
      if (const int t = agent->thor_object(ra.object);
          t >= 0 && std::find(known.begin(), known.end(), t) != known.end())
        if (const int r = rooms.of_object[static_cast<size_t>(t)]; r >= 0) share[static_cast<size_t>(r)] += ra.share;
    for (size_t i = 0; i < out.size(); ++i) {
      char s[16];
      std::snprintf(s, sizeof s, " %.2f", share[i]);
      out[i].label += s;
    }
  }
  return out;
}

}  // namespace

runtime::SearchPicture episode_picture(const sim::SearchWorld& w, const sim::Episode& e, const std::string& method,
                                       const sim::EpisodeResult& r, const std::vector<int>& known,
                                       const SearcherAgent* agent) {
  runtime::SearchPicture pic;
  pic.path = r.path;
  std::map<int, size_t> at;  // THOR object -> picture object
  for (int i : known) {
    at[i] = pic.objects.size();
    pic.objects.push_back({w.cell_of(i), w.scene().objects[static_cast<size_t>(i)].type, -1, 0, 0});
  }
  if (agent) {
    int rank = 0;
    for (const auto& ra : agent->searcher().first_ranking())
      if (auto it = at.find(agent->thor_object(ra.object)); it != at.end()) {
        pic.objects[it->second].probability = ra.share;
        pic.objects[it->second].rank = ++rank;
      }
    const auto& visited = agent->searcher().visited();
    for (size_t v = 0; v < visited.size(); ++v)
      if (auto it = at.find(agent->thor_object(visited[v])); it != at.end() && pic.objects[it->second].visit == 0)
        pic.objects[it->second].visit = static_cast<int>(v) + 1;
  }
  for (int o : w.objects_of_type(e.target)) pic.targets.push_back(w.cell_of(o));
  pic.regions = room_regions(w, known, agent);
  char title[256];
  std::snprintf(title, sizeof title, "%s %s, %s: %s, %d steps, SPL %.2f", e.scene.c_str(), e.target.c_str(),
                method.c_str(), r.success ? "success" : "failure", r.steps, r.spl);
  pic.title = title;
  return pic;
}

SearchBenchmarkReport run_search_benchmark(const runtime::RuntimeModel& model, const std::string& data_dir,
                                           const SearchBenchmarkOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  validate(options);
  Bench b{model, fs::path(data_dir), options, {}, {}, {}, {}, {}, {}, {}, {}, {}, {}};
  b.params =
      runtime::DetectorProfile::load(options.detector_profile.empty() ? b.data / "cos_pomdp" / "detector_params.csv"
                                                                      : fs::path(options.detector_profile));
  b.classes = load_object_classes(b.data / "cos_pomdp" / "object_classes.json");
  SearchBenchmarkReport report;
  report.options = options;
  load_worlds(b);
  for (const auto& [type, category] : b.cx.categories)
    report.mapping[type] = category < 0 ? "" : model.vocabulary()[static_cast<size_t>(category)];
  draw_episodes(b, report);
  run_jobs(b, report);
  score_report(report);
  if (!options.png_dir.empty()) draw_pictures(b, report);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace gnnav::eval
