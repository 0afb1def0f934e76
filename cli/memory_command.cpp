// `gnnav memory inspect FILE`: what a home's memory holds, per type its likeliest places.
#include <algorithm>
#include <cstdio>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "commands.h"
#include "gnnav/common/hash.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/runtime/home_memory_file.h"

namespace gnnav::cli {
namespace {

struct InspectArgs {
  std::string file;
  int top = 3;
  bool json = false;
};

struct PlaceSummary {
  std::string place;
  double belief = 0;
  int found = 0, missed = 0;
  double last_found = -1;
};

// Per type: every place memory mentions for it, with an even prior over them, at the latest day.
std::map<std::string, std::vector<PlaceSummary>> summarise(const runtime::HomeMemory& m) {
  std::map<std::string, std::map<std::string, PlaceSummary>> by;
  for (const auto& r : m.records()) {
    PlaceSummary& p = by[r.label][r.place];
    p.place = r.place;
    if (r.kind == runtime::MemoryKind::kFound)
      ++p.found, p.last_found = std::max(p.last_found, r.day);
    else
      ++p.missed;
  }
  std::map<std::string, std::vector<PlaceSummary>> out;
  for (auto& [label, places] : by) {
    std::vector<std::string> keys;
    for (const auto& [k, p] : places) keys.push_back(k);
    const std::vector<double> even(keys.size(), 1.0 / static_cast<double>(keys.size()));
    const std::vector<double> b = m.belief(label, keys, even, m.latest_day());
    auto& list = out[label];
    for (size_t i = 0; i < keys.size(); ++i) list.push_back(places[keys[i]]), list.back().belief = b[i];
    std::stable_sort(list.begin(), list.end(),
                     [](const PlaceSummary& x, const PlaceSummary& y) { return x.belief > y.belief; });
  }
  return out;
}

void print_json(const runtime::HomeMemory& m, const std::map<std::string, std::vector<PlaceSummary>>& s, int top) {
  JsonWriter j;
  j.begin_object()
      .field("home", hex64(m.fingerprint()))
      .field("records", static_cast<uint64_t>(m.size()))
      .field("latest_day", m.latest_day());
  j.key("types").begin_object();
  for (const auto& [label, list] : s) {
    j.key(label).begin_array();
    for (size_t i = 0; i < list.size() && static_cast<int>(i) < top; ++i)
      j.begin_object()
          .field("place", list[i].place)
          .field("belief", list[i].belief)
          .field("found", list[i].found)
          .field("missed", list[i].missed)
          .field("last_found", list[i].last_found)
          .end_object();
    j.end_array();
  }
  j.end_object().end_object();
  std::printf("%s\n", j.str().c_str());
}

void run_inspect(const InspectArgs& a) {
  const runtime::HomeMemory m = runtime::load_home_memory(a.file);
  const auto s = summarise(m);
  if (a.json) return print_json(m, s, a.top);
  std::printf("home %s: %zu records, %zu types, latest day %.2f\n", hex64(m.fingerprint()).c_str(), m.size(), s.size(),
              m.latest_day());
  std::printf("(belief: an even prior over the places memory names for the type, at the latest day)\n\n");
  for (const auto& [label, list] : s) {
    std::printf("%s\n", label.c_str());
    for (size_t i = 0; i < list.size() && static_cast<int>(i) < a.top; ++i)
      std::printf("  %5.1f%%  %-48s found %d, missed %d%s\n", 100 * list[i].belief, list[i].place.c_str(),
                  list[i].found, list[i].missed,
                  list[i].last_found >= 0
                      ? (", last found on day " + std::to_string(list[i].last_found).substr(0, 6)).c_str()
                      : "");
  }
}

}  // namespace

void add_memory_command(CLI::App& app) {
  auto* mem = app.add_subcommand("memory", "A home's memory of where things were found (runtime/home_memory.h)");
  mem->require_subcommand(1);
  auto a = std::make_shared<InspectArgs>();
  auto* in = mem->add_subcommand("inspect", "Show, per type, its likeliest places in a memory file");
  in->add_option("file", a->file, "The memory file (gnnav serve's save_memory, or HomeMemory::save)")
      ->required()
      ->check(CLI::ExistingFile);
  in->add_option("--top", a->top, "Places per type")->check(CLI::PositiveNumber)->capture_default_str();
  in->add_flag("--json", a->json, "JSON instead of a table");
  in->callback([a] { run_inspect(*a); });
}

}  // namespace gnnav::cli
