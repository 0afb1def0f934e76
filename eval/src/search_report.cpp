// The report of `gnnav eval search` (search_benchmark.h): the scores per method and room type,
// the paired differences against the product, the failures by cause, as JSON and as Markdown.
#include <algorithm>
#include <cmath>
#include <cstdio>

#include "gnnav/common/random.h"
#include "gnnav/eval/search_benchmark.h"
#include "gnnav/runtime/searcher_setup.h"
#include "gnnav/sim/thor_links.h"

namespace gnnav::eval {
namespace {

// Mean and the half-width of its 95% interval (normal approximation, as COS-POMDP reports them).
std::pair<double, double> mean_ci95(const std::vector<double>& xs) {
  if (xs.empty()) return {0, 0};
  const double n = static_cast<double>(xs.size());
  double sum = 0, sum2 = 0;
  for (double x : xs) sum += x, sum2 += x * x;
  const double mean = sum / n;
  const double var = n > 1 ? std::max(0.0, (sum2 - n * mean * mean) / (n - 1)) : 0.0;
  return {mean, 1.96 * std::sqrt(var / n)};
}

// The 2.5% and 97.5% quantiles of a sample (sorted here).
std::pair<double, double> percentile_95(std::vector<double> xs) {
  std::sort(xs.begin(), xs.end());
  const auto at = [&](double q) { return xs[static_cast<size_t>(std::floor(q * static_cast<double>(xs.size() - 1)))]; };
  return {at(0.025), at(0.975)};
}

}  // namespace

MethodScore score_episodes(const std::vector<const sim::EpisodeResult*>& rs) {
  MethodScore s;
  s.episodes = static_cast<int>(rs.size());
  if (rs.empty()) return s;
  std::vector<double> spl, steps;
  for (const auto* r : rs) {
    spl.push_back(r->spl);
    if (r->success) ++s.successes, steps.push_back(r->steps);
  }
  const double n = static_cast<double>(rs.size());
  s.success_rate = s.successes / n;
  s.success_rate_ci95 = 1.96 * std::sqrt(s.success_rate * (1 - s.success_rate) / n);
  std::tie(s.spl, s.spl_ci95) = mean_ci95(spl);
  std::tie(s.mean_steps_success, s.mean_steps_success_ci95) = mean_ci95(steps);
  return s;
}

PairedDifference paired_difference(const std::vector<const sim::EpisodeResult*>& method,
                                   const std::vector<const sim::EpisodeResult*>& product, int resamples,
                                   uint64_t seed) {
  if (method.size() != product.size()) throw Error("paired difference: the two methods ran different episodes");
  std::vector<double> ds(method.size()), dl(method.size());
  for (size_t i = 0; i < method.size(); ++i) {
    ds[i] = (method[i]->success ? 1.0 : 0.0) - (product[i]->success ? 1.0 : 0.0);
    dl[i] = method[i]->spl - product[i]->spl;
  }
  return paired_difference(ds, dl, resamples, seed);
}

PairedDifference paired_difference(const std::vector<double>& ds, const std::vector<double>& dl, int resamples,
                                   uint64_t seed) {
  if (ds.size() != dl.size()) throw Error("paired difference: success and SPL differences of different episodes");
  PairedDifference d;
  d.episodes = static_cast<int>(ds.size());
  if (ds.empty()) return d;
  const size_t n = ds.size();
  for (size_t i = 0; i < n; ++i) d.success += ds[i] / static_cast<double>(n), d.spl += dl[i] / static_cast<double>(n);
  Rng rng(seed);
  std::vector<double> bs(static_cast<size_t>(resamples)), bl(static_cast<size_t>(resamples));
  for (int b = 0; b < resamples; ++b) {
    double s = 0, l = 0;
    for (size_t k = 0; k < n; ++k) {
      const size_t i = rng.below(n);
      s += ds[i], l += dl[i];
    }
    bs[static_cast<size_t>(b)] = s / static_cast<double>(n);
    bl[static_cast<size_t>(b)] = l / static_cast<double>(n);
  }
  std::tie(d.success_lo, d.success_hi) = percentile_95(std::move(bs));
  std::tie(d.spl_lo, d.spl_hi) = percentile_95(std::move(bl));
  return d;
}

const std::vector<std::string>& failure_causes() {
  static const std::vector<std::string> c = {"wrong_done", "out_of_steps", "never_detected", "never_in_view"};
  return c;
}

std::string failure_cause(const sim::EpisodeResult& r) {
  if (r.success) return "";
  if (r.done) return "wrong_done";
  if (r.first_detected >= 0) return "out_of_steps";
  return r.first_in_view >= 0 ? "never_detected" : "never_in_view";
}

namespace {

// The room types the tables show, then "all".
std::vector<std::string> rooms_and_all() {
  std::vector<std::string> out = sim::room_types();
  out.emplace_back("all");
  return out;
}

std::vector<const sim::EpisodeResult*> results_of(const SearchBenchmarkReport& report, const std::string& method,
                                                  const std::string& room) {
  std::vector<const sim::EpisodeResult*> rs;
  for (const auto& r : report.records)
    if (r.method == method && (room == "all" || r.episode.room_type == room)) rs.push_back(&r.result);
  return rs;
}

}  // namespace

void score_report(SearchBenchmarkReport& report) {
  const auto& methods = report.options.methods;
  const bool paired = std::find(methods.begin(), methods.end(), report.options.product) != methods.end();
  for (const auto& method : methods)
    for (const auto& room : rooms_and_all()) {
      const auto rs = results_of(report, method, room);
      if (room != "all") report.scores[method][room] = score_episodes(rs);
      auto& causes = report.failures[method][room];
      for (const auto& c : failure_causes()) causes[c] = 0;
      for (const auto* r : rs)
        if (!r->success) ++causes[failure_cause(*r)];
      if (paired && method != report.options.product)
        report.paired[method][room] = paired_difference(rs, results_of(report, report.options.product, room),
                                                        report.options.bootstrap, report.options.seed ^ 0x5eed);
    }
}

void MethodScore::to_json(JsonWriter& j) const {
  j.begin_object()
      .field("success_rate", success_rate)
      .field("success_rate_ci95", success_rate_ci95)
      .field("spl", spl)
      .field("spl_ci95", spl_ci95)
      .field("mean_steps_success", mean_steps_success)
      .field("mean_steps_success_ci95", mean_steps_success_ci95)
      .field("successes", successes)
      .field("episodes", episodes)
      .end_object();
}

void PairedDifference::to_json(JsonWriter& j) const {
  j.begin_object().field("episodes", episodes);
  j.field("success", success).field("success_lo", success_lo).field("success_hi", success_hi);
  j.field("spl", spl).field("spl_lo", spl_lo).field("spl_hi", spl_hi).end_object();
}

void EpisodeRecord::to_json(JsonWriter& j) const {
  j.begin_object().field("scene", episode.scene).field("target", episode.target).field("method", method);
  j.field("target_room", episode.room_type);
  j.key("start")
      .begin_array()
      .value(episode.start.cell.col)
      .value(episode.start.cell.row)
      .value(episode.start.heading)
      .end_array();
  j.field("seed", episode.seed)
      .field("shortest_m", episode.shortest_m)
      .field("success", result.success)
      .field("done", result.done);
  j.field("steps", result.steps).field("path_m", result.path_m).field("spl", result.spl);
  j.field("failure", failure_cause(result))
      .field("first_in_view", result.first_in_view)
      .field("first_detected", result.first_detected);
  j.field("known_objects", known_objects).field("target_known", target_known);
  j.field("target_on_known", target_on_known).end_object();
}

namespace {

// The settings, with the one success rule and the known-map rule spelled out for the reader.
void search_settings_json(JsonWriter& j, const SearchBenchmarkOptions& o) {
  const runtime::SearcherOptions& s = o.searcher;
  j.key("settings").begin_object().field("set", o.homes.empty() ? o.set : "homes " + o.homes);
  j.field("starts", o.starts).field("max_steps", s.max_steps);
  j.field("ideal_detection", o.ideal_detection).field("confirmations", o.confirmations);
  j.field("success_distance_m", s.success_distance_m).field("fov_deg", s.map.fov_deg);
  j.field("success_rule",
          "Done while a target instance is within 1.0 m, in the 90-degree field of view and in line of sight (ground "
          "truth)");
  j.field("known_map",
          "furniture and fixtures only: not pickupable (pushable furniture included), never of the target's type or "
          "category");
  j.key("searcher").begin_object();  // every option, by the names serve, Python and ROS take
  for (const auto& opt : runtime::searcher_option_table(s)) j.field(opt.name, opt.value);
  j.end_object();
  // gnn's P(room | target) in a home (room_prior.h): off without word vectors.
  j.key("room_prior").begin_object().field("word_vectors", !o.room_vectors.empty());
  j.field("sharpness", o.rooms.sharpness).field("context_weight", o.rooms.context_weight).end_object();
  j.field("product", o.product).field("bootstrap", o.bootstrap);
  j.key("methods").begin_array();
  for (const auto& m : o.methods) j.value(m);
  j.end_array().end_object();
}

void search_strings_json(JsonWriter& j, const std::string& key, const std::vector<std::string>& v) {
  j.key(key).begin_array();
  for (const auto& s : v) j.value(s);
  j.end_array();
}

// Every AI2-THOR type -> its model category, null when it does not map.
void search_mapping_json(JsonWriter& j, const std::map<std::string, std::string>& mapping) {
  j.key("mapping").begin_object();
  for (const auto& [type, category] : mapping) {
    j.key(type);
    if (category.empty())
      j.null();
    else
      j.value(category);
  }
  j.end_object();
}

void search_analysis_json(JsonWriter& j, const SearchBenchmarkReport& r) {
  j.key("paired").begin_object();
  for (const auto& [method, rooms] : r.paired) {
    j.key(method).begin_object();
    for (const auto& [room, d] : rooms) d.to_json(j.key(room));
    j.end_object();
  }
  j.end_object().key("failures").begin_object();
  for (const auto& [method, rooms] : r.failures) {
    j.key(method).begin_object();
    for (const auto& [room, causes] : rooms) {
      j.key(room).begin_object();
      for (const auto& [cause, n] : causes) j.field(cause, n);
      j.end_object();
    }
    j.end_object();
  }
  j.end_object();
}

}  // namespace

std::string search_benchmark_json(const SearchBenchmarkReport& r) {
  JsonWriter j;
  j.begin_object();
  search_settings_json(j, r.options);
  j.field("seed", r.options.seed);
  j.key("methods").begin_object();
  for (const auto& [method, rooms] : r.scores) {
    j.key(method).begin_object();
    for (const auto& [room, s] : rooms) s.to_json(j.key(room));
    j.end_object();
  }
  j.end_object();
  search_analysis_json(j, r);
  j.field("pairs", r.pairs)
      .field("skipped_hidden", r.skipped_hidden)
      .field("skipped_unreachable", r.skipped_unreachable);
  j.field("skipped_unmapped", r.skipped_unmapped);
  search_strings_json(j, "unmapped_targets", r.unmapped_targets);
  search_strings_json(j, "fixture_targets", r.fixture_targets);
  j.field("seconds", r.seconds);
  search_mapping_json(j, r.mapping);
  j.key("episodes").begin_array();
  for (const auto& e : r.records) e.to_json(j);
  j.end_array().end_object();
  return j.str() + "\n";
}

namespace {

constexpr const char* kRoomTitles[] = {"Kitchen", "Living room", "Bedroom", "Bathroom"};

std::string markdown_header(const SearchBenchmarkReport& r) {
  char line[640];
  const runtime::SearcherOptions& s = r.options.searcher;
  const std::string set = r.options.homes.empty() ? r.options.set
                                                  : "whole homes " + r.options.homes +
                                                        " (each room row: the episodes whose target is that room's)";
  std::snprintf(
      line, sizeof line,
      "Set %s, %d start poses per (floorplan, target), %d actions at most, %s detection, %s, seed %llu. "
      "One success rule for every method: Done with a target instance within 1.0 m, in view and in line of sight. "
      "The searcher: look cost %g, prior weight %g, Done at P >= %g (%g on the last action).\n\n",
      set.c_str(), r.options.starts, s.max_steps,
      r.options.ideal_detection ? "ideal" : "noisy (COS-POMDP's detector rates)",
      r.options.confirmations == 0
          ? "no external confirmation guard"
          : ("a " + std::to_string(r.options.confirmations) + "-sighting guard on every method").c_str(),
      static_cast<unsigned long long>(r.options.seed), s.look_cost, s.prior_weight, s.confirm_probability,
      s.final_probability);
  std::string out = "# Object search: SPL, success rate and steps on success per room type (%, with 95% intervals)\n\n";
  out += line;
  out += "| method |";
  for (const char* n : kRoomTitles) out += std::string(" ") + n + " SPL | SR | steps |";
  out += "\n| --- |";
  for (int i = 0; i < 12; ++i) out += " --- |";
  return out + "\n";
}

// "+3.1 [-1.2, +7.4]", or with " (within noise)" appended when the interval spans zero.
std::string difference_cell(double mean, double lo, double hi) {
  char cell[96];
  std::snprintf(cell, sizeof cell, "%+.1f [%+.1f, %+.1f]%s", 100 * mean, 100 * lo, 100 * hi,
                lo <= 0 && hi >= 0 ? " ~" : "");
  return cell;
}

std::string markdown_paired(const SearchBenchmarkReport& r) {
  if (r.paired.empty()) return "";
  std::string out = "\n## Paired differences against " + r.options.product + " on the same episodes (method - " +
                    r.options.product +
                    ", points, bootstrap 95% interval; ~ marks an interval that spans zero: within noise)\n\n"
                    "| method | measure | Kitchen | Living room | Bedroom | Bathroom | all |\n"
                    "| --- | --- | --- | --- | --- | --- | --- |\n";
  for (const auto& method : r.options.methods) {
    const auto it = r.paired.find(method);
    if (it == r.paired.end()) continue;
    for (const char* measure : {"SR", "SPL"}) {
      out += "| " + method + " | " + measure + " |";
      for (const auto& room : rooms_and_all()) {
        const PairedDifference& d = it->second.at(room);
        out += " " +
               (measure[1] == 'R' ? difference_cell(d.success, d.success_lo, d.success_hi)
                                  : difference_cell(d.spl, d.spl_lo, d.spl_hi)) +
               " |";
      }
      out += "\n";
    }
  }
  return out;
}

std::string markdown_failures(const SearchBenchmarkReport& r) {
  std::string out =
      "\n## Failures by cause (episodes; wrong_done: Done without the target in reach; out_of_steps: the budget ran "
      "out after a true detection; never_detected: in view at some step, never detected; never_in_view: never in "
      "the detector's view)\n\n| method |";
  for (const auto& c : failure_causes()) out += " " + c + " |";
  out += " per room type (kitchen / living / bedroom / bathroom) |\n| --- |";
  for (size_t i = 0; i <= failure_causes().size(); ++i) out += " --- |";
  out += "\n";
  for (const auto& method : r.options.methods) {
    const auto& rooms = r.failures.at(method);
    out += "| " + method + " |";
    for (const auto& c : failure_causes()) out += " " + std::to_string(rooms.at("all").at(c)) + " |";
    std::string per;
    for (const auto& room : sim::room_types()) {
      int n = 0;
      for (const auto& c : failure_causes()) n += rooms.at(room).at(c);
      per += (per.empty() ? "" : " / ") + std::to_string(n);
    }
    out += " " + per + " |\n";
  }
  return out;
}

std::string markdown_footer(const SearchBenchmarkReport& r) {
  char line[512];
  std::string out = "\nEpisodes per room type:";
  for (const auto& room : sim::room_types()) {
    const auto& m = r.scores.begin()->second;
    const auto it = m.find(room);
    std::snprintf(line, sizeof line, " %s %d;", room.c_str(), it == m.end() ? 0 : it->second.episodes);
    out += line;
  }
  std::snprintf(line, sizeof line,
                " (floorplan, target) pairs %d, skipped: %d target inside closed containers only, %d unreachable, %d "
                "not in the model. %.1f s.\n",
                r.pairs, r.skipped_hidden, r.skipped_unreachable, r.skipped_unmapped, r.seconds);
  out += line;
  if (!r.unmapped_targets.empty()) {
    out += "Targets that do not map onto the model (skipped for every method):";
    for (const auto& t : r.unmapped_targets) out += " " + t + ";";
    out += "\n";
  }
  if (!r.fixture_targets.empty()) {
    out += "Targets that are fixtures themselves, searched with their own instances unknown:";
    for (const auto& t : r.fixture_targets) out += " " + t;
    out += ".\n";
  }
  return out;
}

}  // namespace

std::string search_benchmark_markdown(const SearchBenchmarkReport& r) {
  std::string out = markdown_header(r);
  char cell[160];
  for (const auto& method : r.options.methods) {
    out += "| " + method + " |";
    for (const auto& room : sim::room_types()) {
      const auto it = r.scores.at(method).find(room);
      const MethodScore s = it == r.scores.at(method).end() ? MethodScore{} : it->second;
      std::snprintf(cell, sizeof cell, " %.1f ± %.1f | %.1f ± %.1f | %.1f |", 100 * s.spl, 100 * s.spl_ci95,
                    100 * s.success_rate, 100 * s.success_rate_ci95, s.mean_steps_success);
      out += cell;
    }
    out += "\n";
  }
  return out + markdown_paired(r) + markdown_failures(r) + markdown_footer(r);
}

}  // namespace gnnav::eval
