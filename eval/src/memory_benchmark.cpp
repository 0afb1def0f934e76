#include "gnnav/eval/memory_benchmark.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <memory>
#include <mutex>
#include <thread>
#include <tuple>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/common/progress.h"
#include "gnnav/eval/benchmark_context.h"
#include "gnnav/eval/search_agents.h"
#include "gnnav/eval/search_benchmark.h"
#include "gnnav/runtime/detector_profile.h"
#include "gnnav/runtime/occupancy_grid.h"
#include "gnnav/sim/floorplans.h"
#include "gnnav/sim/home_world.h"
#include "gnnav/sim/thor_links.h"

namespace gnnav::eval {
namespace fs = std::filesystem;

namespace {

// A home's places for memory: its stationary objects but the Floor, keyed by their THOR ids,
// with their boxes, in scene order.
runtime::SceneGraph home_places(const sim::ThorScene& scene) {
  runtime::SceneGraph g;
  for (const sim::ThorObject& o : scene.objects) {
    if (!sim::is_stationary(o) || o.type == "Floor") continue;
    runtime::SceneObject so;
    so.label = o.type;
    so.position = o.position;
    so.box = runtime::Box3{o.box_center - o.box_size / 2, o.box_center + o.box_size / 2};
    so.stationary = true;
    so.key = o.id;
    g.add(std::move(so));
  }
  return g;
}

// Watches every observation of an agent for the memory: detections at places, and the places
// seen closely (within the success distance, in view). It never changes an action.
class MemoryWatcher : public sim::SearchAgent {
 public:
  MemoryWatcher(const sim::SearchWorld& world, const runtime::SceneGraph& places,
                std::unique_ptr<sim::SearchAgent> inner, runtime::MemoryRecorder recorder)
      : world_(world), places_(places), inner_(std::move(inner)), recorder_(std::move(recorder)) {}
  std::optional<runtime::Action> act(const sim::Observation& obs) override {
    for (const auto& d : obs.detections)
      recorder_.seen(
          places_, d.type,
          Eigen::Vector3f(static_cast<float>(d.xz[0]), static_cast<float>(d.y), static_cast<float>(d.xz[1])));
    const double reach = world_.options().success_distance_m;
    for (int p = 0; p < places_.size(); ++p) {
      const auto& pos = places_.object(p).position;
      if (world_.in_view(obs.pose, {pos.x(), pos.z()}, reach)) recorder_.looked_at(places_, p);
    }
    return inner_->act(obs);
  }
  std::vector<runtime::MemoryRecord> records() const { return recorder_.records(); }

 private:
  const sim::SearchWorld& world_;
  const runtime::SceneGraph& places_;
  std::unique_ptr<sim::SearchAgent> inner_;
  runtime::MemoryRecorder recorder_;
};

struct Home {
  std::vector<sim::ThorScene> layouts;  // per day
  runtime::OccupancyGrid reachable;
  runtime::SceneGraph places;
  runtime::HomeMemory memory;
  std::vector<sim::WorldRooms> rooms;  // per day, in a whole home (empty: one floorplan)
};

struct Job {
  size_t home = 0;
  sim::Episode episode;
  int start = 0;
  bool with_memory = false;
};

// Everything a day's jobs share, built before its threads start.
struct Day {
  int index = 0;
  std::vector<std::unique_ptr<sim::SearchWorld>> worlds;  // per home
  std::vector<std::unique_ptr<sim::DetectorSimulator>> detectors;
  std::vector<char> accepted;  // per home: the layout is its home's (memory applies)
  std::vector<Job> jobs;
};

struct Bench {
  const runtime::RuntimeModel& model;
  fs::path data;
  MemoryBenchmarkOptions options;
  runtime::DetectorProfile params;
  std::map<std::string, CosClasses>
      classes;  // per room type: targets, and with the correlated classes the false positives
  std::vector<Home> homes;
  BenchmarkContext cx;
};

void validate(const MemoryBenchmarkOptions& o) {
  if (o.days < 1 || o.starts < 1) throw Error("eval memory: --days and --starts must be at least 1");
  o.searcher.validate();
  if (o.confirmations < 0) throw Error("eval memory: --confirm must be 0 (no guard) or a number of sightings");
  if (!(o.layout.move_probability >= 0 && o.layout.move_probability <= 1))
    throw Error("eval memory: --move-probability must be in [0, 1]");
  o.memory.validate();
}

// One floorplan's layouts over the days: generated from day 0, or read from options.layouts
// (and written to options.write_layouts when asked).
std::vector<sim::ThorScene> floorplan_layouts(const Bench& b, const sim::ThorScene& room, const sim::SeenOn& seen) {
  std::vector<sim::ThorScene> layouts = b.options.layouts.empty()
                                            ? sim::make_layouts(room, seen, b.options.days, b.options.layout)
                                            : sim::load_layouts(b.options.layouts, room.name, b.options.days);
  if (!b.options.write_layouts.empty()) {
    fs::create_directories(b.options.write_layouts);
    for (size_t k = 0; k < layouts.size(); ++k)
      write_file_atomically(fs::path(b.options.write_layouts) / (room.name + "_ep" + std::to_string(k) + ".json"),
                            sim::thor_scene_json(layouts[k]));
  }
  return layouts;
}

Home new_home(const sim::ThorScene& day0, runtime::OccupancyGrid reachable, const Bench& b) {
  Home h{{}, std::move(reachable), home_places(day0), runtime::HomeMemory(), {}};
  h.memory = runtime::HomeMemory(runtime::home_fingerprint(h.places), b.options.memory);
  return h;
}

// A whole home's days: each room's layouts, laid out as the home's rooms are (home_world.h).
Home load_whole_home(const Bench& b, int number, const sim::SeenOn& seen) {
  const sim::Home home = sim::load_home(b.data, number);
  std::array<std::vector<sim::ThorScene>, 4> rooms;
  for (size_t i = 0; i < 4; ++i)
    rooms[i] = floorplan_layouts(b, sim::load_floorplan(b.data, sim::home_floorplans(number)[i]), seen);
  Home h = new_home(home.scene, home.reachable, b);
  for (int k = 0; k < b.options.days; ++k) {
    const auto day = static_cast<size_t>(k);
    sim::Home later = sim::rearranged_home(home, {rooms[0][day], rooms[1][day], rooms[2][day], rooms[3][day]});
    h.layouts.push_back(std::move(later.scene));
    h.rooms.push_back(std::move(later.layout));
  }
  return h;
}

void load_homes(Bench& b) {
  const sim::SeenOn seen = sim::seen_on(sim::load_training_floorplans(b.data));
  if (!b.options.homes.empty()) {
    for (int n : sim::parse_home_set(b.options.homes).homes) b.homes.push_back(load_whole_home(b, n, seen));
  } else {
    for (int n : sim::floorplan_range(b.options.floorplans)) {
      const sim::ThorScene room = sim::load_floorplan(b.data, n);
      Home h = new_home(room, runtime::load_thor_reachable(b.data / "reachable" / (room.name + ".json")), b);
      h.layouts = floorplan_layouts(b, room, seen);
      b.homes.push_back(std::move(h));
    }
  }
  std::vector<const sim::ThorScene*> scenes;
  for (const Home& h : b.homes)
    for (const sim::ThorScene& s : h.layouts) scenes.push_back(&s);
  BenchmarkContextOptions co;
  co.vectors = b.options.vectors;
  co.room_vectors = b.options.room_vectors;
  co.rooms = b.options.rooms;
  b.cx = make_benchmark_context(b.model, b.data, scenes, co);
}

// Each target with its room type: the floorplan's, or in a home the target's room.
std::vector<std::pair<std::string, std::string>> targets_of(const Bench& b, const sim::SearchWorld& w) {
  const bool all =
      b.options.all_targets || (!b.options.homes.empty() && !sim::parse_home_set(b.options.homes).cos_targets);
  return episode_targets_by_room(b.classes, w, all);
}

// The day's worlds and its episodes (the same draws every day: seeded by floorplan, target and
// start), each once per method.
Day make_day(const Bench& b, int index) {
  Day d;
  d.index = index;
  for (size_t h = 0; h < b.homes.size(); ++h) {
    const Home& home = b.homes[h];
    const auto day = static_cast<size_t>(index);
    d.worlds.push_back(std::make_unique<sim::SearchWorld>(home.layouts[day], home.reachable, sim::SearchWorldOptions{},
                                                          home.rooms.empty() ? sim::WorldRooms{} : home.rooms[day]));
    const sim::SearchWorld& w = *d.worlds.back();
    d.detectors.push_back(std::make_unique<sim::DetectorSimulator>(w, b.params, b.options.ideal_detection,
                                                                   false_positive_classes(b.classes, w)));
    d.accepted.push_back(runtime::home_fingerprint(home_places(w.scene())) == home.memory.fingerprint());
    for (const auto& [target, target_room] : targets_of(b, w)) {
      const auto instances = w.objects_of_type(target);
      const auto c = b.cx.categories.find(target);
      if (instances.empty() || c == b.cx.categories.end() || c->second < 0) continue;
      if (std::all_of(instances.begin(), instances.end(), [&](int o) { return w.hidden(o); })) continue;
      for (int k = 0; k < b.options.starts; ++k)
        if (auto e =
                sim::draw_episode(w, static_cast<int>(h), target,
                                  b.options.seed ^ fnv1a64(w.scene().name + "/" + target + "/" + std::to_string(k)))) {
          e->room_type = target_room;
          for (bool with : {false, true}) d.jobs.push_back({h, *e, k, with});
        }
    }
  }
  return d;
}

struct JobResult {
  sim::EpisodeResult result;
  std::vector<runtime::MemoryRecord> records;
};

JobResult run_job(const Bench& b, const Day& d, const Job& j) {
  const Home& home = b.homes[j.home];
  const sim::SearchWorld& w = *d.worlds[j.home];
  PriorInputs in = b.cx.inputs(w, j.episode.target, j.episode.seed, j.episode.start.cell, nullptr);
  const bool remember = j.with_memory && d.accepted[j.home];
  if (remember) in.memory = &home.memory, in.memory_day = d.index;
  std::unique_ptr<sim::SearchAgent> agent =
      make_searcher_agent("gnn", in, b.options.searcher,
                          sim::told_rates(b.params, w.room_type(), j.episode.target, b.options.ideal_detection));
  if (b.options.confirmations > 0)
    agent = std::make_unique<ConfirmationGuard>(w, std::move(agent), j.episode.target, b.options.confirmations);
  MemoryWatcher* watcher = nullptr;
  if (remember) {
    auto wrapped = std::make_unique<MemoryWatcher>(
        w, home.places, std::move(agent),
        runtime::MemoryRecorder(&home.memory, j.episode.target, d.index, b.options.searcher.memory_sightings));
    watcher = wrapped.get();
    agent = std::move(wrapped);
  }
  JobResult r;
  r.result = sim::run_episode(w, j.episode, *agent, *d.detectors[j.home], b.options.searcher.max_steps);
  if (watcher) r.records = watcher->records();
  return r;
}

// The day's jobs on a small thread pool; results land in job order.
std::vector<JobResult> run_day(const Bench& b, const Day& d, ProgressBar& bar, std::atomic<size_t>& finished) {
  std::vector<JobResult> out(d.jobs.size());
  std::atomic<size_t> next{0};
  std::mutex error_mutex;
  std::string first_error;
  auto worker = [&] {
    for (size_t j; (j = next.fetch_add(1)) < d.jobs.size(); ++finished) {
      try {
        out[j] = run_job(b, d, d.jobs[j]);
      } catch (const std::exception& ex) {
        std::lock_guard<std::mutex> lock(error_mutex);
        if (first_error.empty())
          first_error = d.jobs[j].episode.scene + " " + d.jobs[j].episode.target + ": " + ex.what();
      }
    }
  };
  const unsigned threads = b.options.threads > 0 ? static_cast<unsigned>(b.options.threads)
                                                 : std::max(1u, std::thread::hardware_concurrency());
  std::vector<std::thread> pool;
  for (unsigned t = 0; t < threads; ++t) pool.emplace_back(worker);
  const size_t target = finished.load() + d.jobs.size();
  while (finished.load() < target) {
    bar.update(finished.load());
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  for (auto& t : pool) t.join();
  bar.update(finished.load());
  if (!first_error.empty()) throw Error("eval memory: day " + std::to_string(d.index) + ": " + first_error);
  return out;
}

// The oracle's day: every movable object of the layout found at its place (its true position),
// and a miss at every place for each type memory expected there but the day did not put there.
std::vector<runtime::MemoryRecord> true_layout_records(const Home& home, const sim::ThorScene& layout, int day) {
  runtime::MemoryRecorder recorder(&home.memory, "", day, 1);
  for (const sim::ThorObject& o : layout.objects)
    if (!sim::is_stationary(o)) recorder.seen(home.places, o.type, o.position);
  for (int p = 0; p < home.places.size(); ++p) recorder.looked_at(home.places, p);
  return recorder.records();
}

// After the day: what the memory agent saw (or, for the oracle, the day's true layout) becomes
// the home's memory, in job order.
void remember_day(Bench& b, const Day& d, const std::vector<JobResult>& results, MemoryBenchmarkReport& report) {
  for (size_t h = 0; h < b.homes.size(); ++h) {
    if (!d.accepted[h]) report.refused.push_back(b.homes[h].layouts[0].name + " day " + std::to_string(d.index));
    if (b.options.oracle_memory && d.accepted[h])
      b.homes[h].memory.add(true_layout_records(b.homes[h], d.worlds[h]->scene(), d.index));
  }
  for (size_t j = 0; j < d.jobs.size(); ++j) {
    const Job& job = d.jobs[j];
    if (job.with_memory && d.accepted[job.home] && !b.options.oracle_memory)
      b.homes[job.home].memory.add(results[j].records);
    const sim::EpisodeResult& r = results[j].result;
    report.records.push_back({job.with_memory ? "memory" : "no-memory", job.episode.scene, job.episode.room_type,
                              job.episode.target, d.index, job.start, r.success, r.spl, r.steps});
  }
}

DayScore day_score(const std::vector<const MemoryEpisodeRecord*>& rs) {
  DayScore s;
  s.episodes = static_cast<int>(rs.size());
  if (rs.empty()) return s;
  for (const auto* r : rs) s.success_rate += r->success, s.spl += r->spl, s.mean_steps += r->steps;
  const double n = static_cast<double>(rs.size());
  s.success_rate /= n, s.spl /= n, s.mean_steps /= n;
  return s;
}

void score(MemoryBenchmarkReport& report) {
  std::vector<std::string> rooms = sim::room_types();
  rooms.emplace_back("all");
  for (const auto& method : memory_methods())
    for (const auto& room : rooms)
      for (int day = 0; day < report.options.days; ++day) {
        std::vector<const MemoryEpisodeRecord*> rs;
        for (const auto& r : report.records)
          if (r.method == method && r.day == day && (room == "all" || r.room_type == room)) rs.push_back(&r);
        report.scores[method][room].push_back(day_score(rs));
      }
}

// Memory minus no memory on the episodes both ran (the same scene, target, start and day).
PairedDifference paired_days(const MemoryBenchmarkReport& report, const std::string& room, int first, int last) {
  std::map<std::tuple<std::string, std::string, int, int>, const MemoryEpisodeRecord*> none;
  for (const auto& r : report.records)
    if (r.method == "no-memory") none[{r.scene, r.target, r.start, r.day}] = &r;
  std::vector<double> ds, dl;
  for (const auto& r : report.records) {
    if (r.method != "memory" || r.day < first || r.day > last || (room != "all" && r.room_type != room)) continue;
    const auto n = none.find({r.scene, r.target, r.start, r.day});
    if (n == none.end()) continue;
    ds.push_back((r.success ? 1.0 : 0.0) - (n->second->success ? 1.0 : 0.0));
    dl.push_back(r.spl - n->second->spl);
  }
  return paired_difference(ds, dl, report.options.bootstrap, report.options.seed ^ 0x6d656d6f7279ULL);
}

void pair_up(MemoryBenchmarkReport& report) {
  std::vector<std::string> rooms = sim::room_types();
  rooms.emplace_back("all");
  for (const auto& room : rooms) {
    for (int day = 0; day < report.options.days; ++day)
      report.paired[room].push_back(paired_days(report, room, day, day));
    report.paired_late[room] = paired_days(report, room, 3, report.options.days - 1);
  }
}

}  // namespace

MemoryBenchmarkReport run_memory_benchmark(const runtime::RuntimeModel& model, const std::string& data,
                                           const MemoryBenchmarkOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  validate(options);
  Bench b{model,
          fs::path(data),
          options,
          runtime::DetectorProfile::load(fs::path(data) / "cos_pomdp" / "detector_params.csv"),
          cos_classes(data),
          {},
          {}};
  load_homes(b);
  MemoryBenchmarkReport report;
  report.options = options;
  std::vector<Day> days;
  size_t jobs = 0;
  for (int k = 0; k < options.days; ++k) days.push_back(make_day(b, k)), jobs += days.back().jobs.size();
  ProgressBar bar("days", jobs, ProgressBar::Unit::kItems, "episodes");
  if (!options.progress) bar.set_enabled(false);
  std::atomic<size_t> finished{0};
  for (const Day& d : days) remember_day(b, d, run_day(b, d, bar, finished), report);
  bar.finish();
  for (const Home& h : b.homes) report.memory_records[h.layouts[0].name] = h.memory.size();
  score(report);
  pair_up(report);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

}  // namespace gnnav::eval
