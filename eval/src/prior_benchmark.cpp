#include "gnnav/eval/prior_benchmark.h"

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>
#include <set>

#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/eval/benchmark_context.h"
#include "gnnav/sim/floorplans.h"
#include "gnnav/sim/search_episode.h"
#include "gnnav/sim/thor_links.h"

namespace gnnav::eval {
namespace fs = std::filesystem;
namespace {

// The fixed types (not the Floor) that hold some instance of `target`.
std::set<std::string> holders_of(const sim::ThorScene& scene, const std::string& target) {
  std::set<std::string> out;
  for (const sim::ThorObject& o : scene.objects) {
    if (o.type != target) continue;
    for (const auto& pid : o.parents)
      if (const int p = scene.find(pid); p >= 0) {
        const sim::ThorObject& h = scene.objects[static_cast<size_t>(p)];
        if (sim::is_stationary(h) && h.type != "Floor") out.insert(h.type);
      }
  }
  return out;
}

// The types in the order the prior ranks their first object (before anything is detected), and
// each type's share, the chance that the target is at one of its objects: their sum when the
// shares are a distribution (a support head, a table), else (link probabilities, which need not
// sum to 1) the chance of any, 1 - prod(1 - p), as if independent.
std::vector<std::string> type_order(runtime::AreaPrior& prior, const PriorInputs& in, std::vector<double>& shares) {
  const std::vector<runtime::Ranked>& ranking = prior.rank();
  double total = 0;
  for (const runtime::Ranked& r : ranking) total += r.share;
  const bool distribution = total <= 1 + 1e-6;
  std::vector<std::string> out;
  std::vector<double> miss;  // per type: the product of (1 - p)
  for (const runtime::Ranked& r : ranking) {
    const std::string& t = in.world->scene().objects[static_cast<size_t>(in.known[static_cast<size_t>(r.object)])].type;
    const auto it = std::find(out.begin(), out.end(), t);
    const size_t i = static_cast<size_t>(it - out.begin());
    if (it == out.end()) out.push_back(t), shares.push_back(0), miss.push_back(1);
    shares[i] += r.share;
    miss[i] *= 1 - std::clamp(r.share, 0.0, 1.0);
  }
  if (!distribution)
    for (size_t i = 0; i < shares.size(); ++i) shares[i] = 1 - miss[i];
  return out;
}

struct World {
  std::unique_ptr<sim::SearchWorld> world;
  TypeScores in_domain;
};

// One case: every ordering's rank of the first right type.
void rank_case(const BenchmarkContext& cx, const World& w, const PriorBenchmarkOptions& o, const sim::Episode& episode,
               PriorCase& c) {
  for (const auto& ordering : o.orderings) {
    const int draws = ordering == "shuffle" ? std::max(1, o.shuffle_draws) : 1;
    double sum = 0;
    PriorScore& score = c.score[ordering];
    score.cases = 1;
    for (int d = 0; d < draws; ++d) {
      PriorInputs in =
          cx.inputs(*w.world, c.target, episode.seed + static_cast<uint64_t>(d), episode.start.cell, &w.in_domain);
      std::vector<double> shares;
      const auto order = type_order(*make_area_prior(ordering, in), in, shares);
      size_t rank = order.size() + 1;
      for (size_t i = 0; i < order.size() && rank > order.size(); ++i)
        if (std::find(c.right.begin(), c.right.end(), order[i]) != c.right.end()) rank = i + 1;
      sum += static_cast<double>(rank);
      score.hit1 += (rank <= 1 ? 1.0 : 0.0) / draws;
      score.hit3 += (rank <= 3 ? 1.0 : 0.0) / draws;
      score.mrr += 1.0 / static_cast<double>(rank) / draws;
      if (d == 0) c.order[ordering] = order, c.shares[ordering] = shares;
    }
    c.rank[ordering] = sum / draws;
  }
}

// Every (floorplan, target) case of the worlds.
std::vector<PriorCase> make_cases(const BenchmarkContext& cx, const std::vector<World>& worlds,
                                  PriorBenchmarkReport& report) {
  std::vector<PriorCase> cases;
  for (const World& w : worlds) {
    const sim::ThorScene& scene = w.world->scene();
    std::set<std::string> types;
    for (const auto& obj : scene.objects)
      if (obj.pickupable) types.insert(obj.type);
    for (const auto& t : types) {
      const auto holders = holders_of(scene, t);
      if (holders.empty()) continue;
      if (cx.categories.at(t) < 0) {
        ++report.skipped_unmapped;
        continue;
      }
      PriorCase c{scene.name, w.world->room_type(), t, {}, {}, {}, {}, {}};
      for (int k : sim::known_objects(scene, t, cx.categories)) {
        const std::string& kt = scene.objects[static_cast<size_t>(k)].type;
        if (holders.count(kt) && std::find(c.right.begin(), c.right.end(), kt) == c.right.end()) c.right.push_back(kt);
      }
      if (c.right.empty()) {
        ++report.skipped_not_known;
        continue;
      }
      std::sort(c.right.begin(), c.right.end());
      cases.push_back(std::move(c));
    }
  }
  return cases;
}

// Means per ordering and room type, overall, and over the hard cases (popular's first type wrong).
void score_cases(PriorBenchmarkReport& report) {
  const bool has_popular = std::find(report.options.orderings.begin(), report.options.orderings.end(), "popular") !=
                           report.options.orderings.end();
  for (const auto& ordering : report.options.orderings)
    for (const auto& c : report.cases) {
      std::vector<std::string> keys = {c.room_type, "overall"};
      if (has_popular && c.score.at("popular").hit1 < 1)
        keys.insert(keys.end(), {"hard_" + c.room_type, "hard_overall"});
      for (const std::string& key : keys) {
        PriorScore& s = report.priors[ordering][key];
        const PriorScore& one = c.score.at(ordering);
        s.hit1 += one.hit1, s.hit3 += one.hit3, s.mrr += one.mrr, ++s.cases;
      }
    }
  for (auto& [ordering, rooms] : report.priors)
    for (auto& [room, s] : rooms) s.hit1 /= s.cases, s.hit3 /= s.cases, s.mrr /= s.cases;
  // Calibration: one (share, holds it) pair per known type of every case (shuffle's first draw).
  for (const auto& ordering : report.options.orderings) {
    Reliability& r = report.calibration[ordering];
    for (const auto& c : report.cases) {
      const auto& order = c.order.at(ordering);
      const auto& shares = c.shares.at(ordering);
      for (size_t i = 0; i < order.size(); ++i)
        r.add(shares[i], std::find(c.right.begin(), c.right.end(), order[i]) != c.right.end());
    }
  }
}

}  // namespace

PriorBenchmarkReport run_prior_benchmark(const runtime::RuntimeModel& model, const std::string& data_dir,
                                         const PriorBenchmarkOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  for (const auto& o : options.orderings)
    if (std::find(area_priors().begin(), area_priors().end(), o) == area_priors().end())
      throw Error("eval prior: unknown ordering \"" + o + "\"");
  const fs::path data(data_dir);
  PriorBenchmarkReport report;
  report.options = options;
  std::vector<World> worlds;
  std::vector<const sim::ThorScene*> scenes;
  for (int n : sim::floorplan_range(options.floorplans)) {
    const auto grid = runtime::load_thor_reachable(data / "reachable" / ("FloorPlan" + std::to_string(n) + ".json"));
    worlds.push_back({std::make_unique<sim::SearchWorld>(sim::load_floorplan(data, n), grid), {}});
    scenes.push_back(&worlds.back().world->scene());
  }
  BenchmarkContextOptions co;
  co.vectors = options.vectors;
  co.counts = options.counts;
  auto wants = [&](const char* o) {
    return std::find(options.orderings.begin(), options.orderings.end(), o) != options.orderings.end();
  };
  co.vg_counts = wants("vg-count");
  co.support_counts = options.support_counts;
  co.vg_support = wants("vg-support");
  co.training = wants("oracle") || wants("popular");
  const BenchmarkContext cx = make_benchmark_context(model, data, scenes, co);
  report.vg_support_matches = cx.vg_support_matches;
  for (auto& w : worlds) w.in_domain = cx.in_domain_for(w.world->scene());
  report.cases = make_cases(cx, worlds, report);
  // Each case from the first start pose `eval search` draws for it (nearest needs one); a
  // floorplan with no free cell at all has no case.
  std::vector<PriorCase> ranked;
  size_t wi = 0;
  for (auto& c : report.cases) {
    while (worlds[wi].world->scene().name != c.scene) ++wi;
    const auto e = sim::draw_episode(*worlds[wi].world, 0, c.target,
                                     options.seed ^ fnv1a64(c.scene + "/" + c.target + "/0"), false);
    if (!e) {
      ++report.skipped_no_start;
      continue;
    }
    rank_case(cx, worlds[wi], options, *e, c);
    ranked.push_back(std::move(c));
  }
  report.cases = std::move(ranked);
  score_cases(report);
  report.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return report;
}

void PriorScore::to_json(JsonWriter& j) const {
  j.begin_object().field("hit1", hit1).field("hit3", hit3).field("mrr", mrr).field("cases", cases).end_object();
}

void PriorCase::to_json(JsonWriter& j) const {
  j.begin_object()
      .field("scene", scene)
      .field("room_type", room_type)
      .field("target", target)
      .key("right")
      .begin_array();
  for (const auto& t : right) j.value(t);
  j.end_array().key("rank").begin_object();
  for (const auto& [o, r] : rank) j.field(o, r);
  j.end_object().key("order").begin_object();
  for (const auto& [o, types] : order) {
    j.key(o).begin_array();
    for (const auto& t : types) j.value(t);
    j.end_array();
  }
  j.end_object().key("shares").begin_object();
  for (const auto& [o, values] : shares) {
    j.key(o).begin_array();
    for (double v : values) j.value(v);
    j.end_array();
  }
  j.end_object().end_object();
}

std::string prior_benchmark_json(const PriorBenchmarkReport& r) {
  JsonWriter j;
  j.begin_object();
  j.key("settings")
      .begin_object()
      .field("floorplans", r.options.floorplans)
      .field("shuffle_draws", r.options.shuffle_draws)
      .field("seed", r.options.seed);
  j.key("orderings").begin_array();
  for (const auto& o : r.options.orderings) j.value(o);
  j.end_array().end_object();
  j.key("priors").begin_object();
  for (const auto& [name, rooms] : r.priors) {
    j.key(name).begin_object();
    for (const auto& [room, s] : rooms) s.to_json(j.key(room));
    j.end_object();
  }
  j.end_object();
  j.field("skipped_unmapped", r.skipped_unmapped)
      .field("skipped_not_known", r.skipped_not_known)
      .field("skipped_no_start", r.skipped_no_start)
      .field("seconds", r.seconds);
  if (!r.vg_support_matches.empty()) {
    j.key("vg_support_matches").begin_object();
    for (const auto& [type, match] : r.vg_support_matches) j.field(type, match);
    j.end_object();
  }
  j.key("calibration").begin_object();
  for (const auto& [name, rel] : r.calibration) rel.to_json(j.key(name));
  j.end_object();
  j.key("cases").begin_array();
  for (const auto& c : r.cases) c.to_json(j);
  j.end_array().end_object();
  return j.str() + "\n";
}

namespace {

// One table: an ordering per row, the room types and overall per column (keys with `prefix`).
std::string score_table(const PriorBenchmarkReport& r, const std::string& prefix) {
  std::string out;
  char line[512];
  const std::vector<std::string> rooms = {"kitchen", "living_room", "bedroom", "bathroom", "overall"};
  out += "| ordering |";
  for (const auto& room : rooms) out += " " + room + " |";
  out += "\n| --- |";
  for (size_t i = 0; i < rooms.size(); ++i) out += " --- |";
  out += "\n";
  for (const auto& name : r.options.orderings) {
    out += "| " + name + " |";
    for (const auto& room : rooms) {
      const auto& m = r.priors.at(name);
      const auto it = m.find(prefix + room);
      if (it == m.end()) {
        out += " - |";
        continue;
      }
      std::snprintf(line, sizeof line, " %.2f / %.2f / %.2f (%d) |", it->second.hit1, it->second.hit3, it->second.mrr,
                    it->second.cases);
      out += line;
    }
    out += "\n";
  }
  return out;
}

// Expected calibration error per ordering, and the first ordering's reliability bins.
std::string calibration_table(const PriorBenchmarkReport& r) {
  if (r.calibration.empty()) return "";
  std::string out =
      "\nCalibration: is a type's share the chance that it holds the target? Expected calibration error over every "
      "(case, known type), 10 bins.\n\n| ordering | ECE | pairs |\n| --- | --- | --- |\n";
  char line[256];
  for (const auto& name : r.options.orderings) {
    const Reliability& rel = r.calibration.at(name);
    std::snprintf(line, sizeof line, "| %s | %.3f | %zu |\n", name.c_str(), rel.ece(), rel.pairs());
    out += line;
  }
  const std::string& first = r.options.orderings.front();
  const Reliability& rel = r.calibration.at(first);
  out += "\n" + first +
         "'s reliability diagram:\n\n| share | types | mean share | frequency |\n| --- | --- | --- | --- |\n";
  for (int b = 0; b < rel.bins(); ++b) {
    if (rel.count(b) == 0) continue;
    std::snprintf(line, sizeof line, "| %.1f-%.1f | %zu | %.3f | %.3f |\n", static_cast<double>(b) / rel.bins(),
                  static_cast<double>(b + 1) / rel.bins(), rel.count(b), rel.confidence(b), rel.frequency(b));
    out += line;
  }
  return out;
}

}  // namespace

std::string prior_benchmark_markdown(const PriorBenchmarkReport& r) {
  std::string out = "# The prior on its own: the first right furniture type, per room type\n\n";
  char line[512];
  std::snprintf(
      line, sizeof line,
      "Floorplans %s; %zu cases (pickupable type with a furniture parent, per floorplan); skipped: %d target not in "
      "the model, %d right furniture not in the known map, %d no free cell to start from. hit@1 / hit@3 / MRR.\n\n",
      r.options.floorplans.c_str(), r.cases.size(), r.skipped_unmapped, r.skipped_not_known, r.skipped_no_start);
  out += line;
  out += score_table(r, "");
  if (r.priors.begin() != r.priors.end() && r.priors.begin()->second.count("hard_overall")) {
    out += "\nThe hard cases: popular's first type is not a right one (only knowing the target helps).\n\n";
    out += score_table(r, "hard_");
  }
  out += calibration_table(r);
  std::snprintf(line, sizeof line, "\n%.1f s.\n", r.seconds);
  return out + line;
}

}  // namespace gnnav::eval
