// The reports of `gnnav eval memory`: JSON for programs, Markdown and a PNG chart for people.
#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cstdio>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/eval/memory_benchmark.h"
#include "gnnav/runtime/searcher_setup.h"
#include "gnnav/sim/thor_links.h"

namespace gnnav::eval {
namespace {

void settings_json(JsonWriter& j, const MemoryBenchmarkOptions& o) {
  j.key("settings").begin_object().field("floorplans", o.homes.empty() ? o.floorplans : "");
  j.field("homes", o.homes).field("days", o.days).field("starts", o.starts);
  j.field("max_steps", o.searcher.max_steps)
      .field("targets", o.all_targets ? "all" : "cos")
      .field("ideal_detection", o.ideal_detection);
  j.field("confirmations", o.confirmations).field("oracle_memory", o.oracle_memory);
  j.field("seed", o.seed).field("layout_seed", o.layout.seed).field("move_probability", o.layout.move_probability);
  j.field("layouts", o.layouts.empty() ? "generated" : o.layouts);
  j.key("room_prior").begin_object().field("word_vectors", !o.room_vectors.empty());
  j.field("sharpness", o.rooms.sharpness).field("context_weight", o.rooms.context_weight).end_object();
  j.key("memory")
      .begin_object()
      .field("prior_strength", o.memory.prior_strength)
      .field("half_life_days", o.memory.half_life_days);
  j.field("miss_weight", o.memory.miss_weight).field("sightings", o.searcher.memory_sightings).end_object();
  j.field("agent",
          "gnn (the product's searcher, runtime/search); memory: the same searcher weighing the areas by "
          "runtime::HomeMemory of days 0..k-1");
  j.key("searcher").begin_object();
  for (const auto& opt : runtime::searcher_option_table(o.searcher)) j.field(opt.name, opt.value);
  j.end_object().field("bootstrap", o.bootstrap);
  j.field("mean_steps", "over every episode; a failure counts its whole budget");
  j.end_object();
}

std::string pct(double v) {
  char b[16];
  std::snprintf(b, sizeof b, "%.1f", 100 * v);
  return b;
}

// "+3.1 [+0.4, +5.9]", with "~" in front when the interval spans zero.
std::string interval(double v, double lo, double hi) {
  char b[64];
  std::snprintf(b, sizeof b, "%s%+.1f [%+.1f, %+.1f]", lo <= 0 && hi >= 0 ? "~" : "", 100 * v, 100 * lo, 100 * hi);
  return b;
}

}  // namespace

void DayScore::to_json(JsonWriter& j, int day) const {
  j.begin_object()
      .field("day", day)
      .field("success_rate", success_rate)
      .field("spl", spl)
      .field("mean_steps", mean_steps)
      .field("episodes", episodes)
      .end_object();
}

void MemoryEpisodeRecord::to_json(JsonWriter& j) const {
  j.begin_object()
      .field("method", method)
      .field("scene", scene)
      .field("target", target)
      .field("day", day)
      .field("start", start)
      .field("success", success)
      .field("spl", spl)
      .field("steps", steps)
      .end_object();
}

std::string memory_benchmark_json(const MemoryBenchmarkReport& r) {
  JsonWriter j;
  j.begin_object();
  settings_json(j, r.options);
  j.key("methods").begin_object();
  for (const auto& [method, rooms] : r.scores) {
    j.key(method).begin_object();
    for (const auto& [room, days] : rooms) {
      j.key(room).begin_array();
      for (size_t d = 0; d < days.size(); ++d) days[d].to_json(j, static_cast<int>(d));
      j.end_array();
    }
    j.end_object();
  }
  j.end_object();
  // memory minus no-memory, per room type and day, and pooled over days 3 on
  j.key("paired").begin_object();
  for (const auto& [room, days] : r.paired) {
    j.key(room).begin_array();
    for (const auto& d : days) d.to_json(j);
    j.end_array();
  }
  j.end_object().key("paired_days_3_on").begin_object();
  for (const auto& [room, d] : r.paired_late) d.to_json(j.key(room));
  j.end_object();
  j.key("refused").begin_array();
  for (const auto& s : r.refused) j.value(s);
  j.end_array().key("memory_records").begin_object();
  for (const auto& [scene, n] : r.memory_records) j.field(scene, static_cast<uint64_t>(n));
  j.end_object().field("seconds", r.seconds);
  j.key("episodes").begin_array();
  for (const auto& e : r.records) e.to_json(j);
  j.end_array().end_object();
  return j.str();
}

std::string memory_benchmark_markdown(const MemoryBenchmarkReport& r) {
  const auto& o = r.options;
  std::string md = "# Days in one home: search with and without memory\n\n";
  md += (o.homes.empty() ? "Floorplans " + o.floorplans : "Whole homes " + o.homes) + ", " + std::to_string(o.days) +
        " days, " + std::to_string(o.starts) + " starts per target, move probability " +
        pct(o.layout.move_probability) + "% per object per day" +
        (o.layouts.empty() ? "" : " (layouts from " + o.layouts + ")") + ". Memory: prior strength " +
        std::to_string(o.memory.prior_strength).substr(0, 4) + ", half-life " +
        std::to_string(o.memory.half_life_days).substr(0, 4) + " days, miss weight " +
        std::to_string(o.memory.miss_weight).substr(0, 4) + ".\n\n";
  if (o.oracle_memory)
    md +=
        "**Oracle memory** (`--oracle-memory`): the memory after each day is that day's true layout, not what the "
        "robot saw. A bound on what memory can buy, not a method.\n\n";
  md +=
      "Δ: memory minus no memory on the same episodes, with a 95% bootstrap interval over the episode pairs; ~ marks "
      "one that spans zero (within noise).\n\n";
  std::vector<std::string> rooms = sim::room_types();
  rooms.emplace_back("all");
  for (const auto& room : rooms) {
    const auto& none = r.scores.at("no-memory").at(room);
    const auto& mem = r.scores.at("memory").at(room);
    md += "## " + room +
          "\n\n| day | episodes | SR no memory | SR memory | ΔSR [95%] | SPL no memory | SPL memory | ΔSPL [95%] | SPL "
          "ratio | steps no memory | steps memory |\n";
    md += "| --- | --- | --- | --- | --- | --- | --- | --- | --- | --- | --- |\n";
    for (size_t d = 0; d < none.size(); ++d) {
      char ratio[16];
      std::snprintf(ratio, sizeof ratio, "%.2f", none[d].spl > 0 ? mem[d].spl / none[d].spl : 0.0);
      char steps[48];
      std::snprintf(steps, sizeof steps, "%.1f | %.1f", none[d].mean_steps, mem[d].mean_steps);
      const PairedDifference& p = r.paired.at(room)[d];
      md += "| " + std::to_string(d) + " | " + std::to_string(none[d].episodes) + " | " + pct(none[d].success_rate) +
            " | " + pct(mem[d].success_rate) + " | " + interval(p.success, p.success_lo, p.success_hi) + " | " +
            pct(none[d].spl) + " | " + pct(mem[d].spl) + " | " + interval(p.spl, p.spl_lo, p.spl_hi) + " | " + ratio +
            " | " + steps + " |\n";
    }
    const PairedDifference& late = r.paired_late.at(room);
    md += "\nDays 3 on, memory minus no memory on " + std::to_string(late.episodes) + " episode pairs: SR " +
          interval(late.success, late.success_lo, late.success_hi) + ", SPL " +
          interval(late.spl, late.spl_lo, late.spl_hi) + ".\n\n";
  }
  if (!r.refused.empty()) {
    md += "Layouts of another home (memory refused by the home fingerprint):";
    for (const auto& s : r.refused) md += " " + s + ";";
    md += "\n\n";
  }
  char secs[32];
  std::snprintf(secs, sizeof secs, "%.0f", r.seconds);
  md += std::string("Ran in ") + secs + " s.\n";
  return md;
}

void write_memory_chart(const std::string& png, const MemoryBenchmarkReport& r) {
  const int pw = 360, ph = 240, left = 60, top = 60, gap = 70, w = 2 * (left + pw) + 90, h = 2 * (top + ph + 30) + 30;
  cv::Mat img(h, w, CV_8UC3, cv::Scalar(255, 255, 255));
  const cv::Scalar axis(60, 60, 60), grid(225, 225, 225),
      colors[2] = {cv::Scalar(90, 90, 200), cv::Scalar(40, 140, 40)};
  const auto& rooms = sim::room_types();
  const int days = std::max(1, r.options.days - 1);
  for (size_t k = 0; k < rooms.size(); ++k) {
    const int x0 = left + static_cast<int>(k % 2) * (pw + left + 40), y0 = top + static_cast<int>(k / 2) * (ph + gap);
    for (int i = 0; i <= 4; ++i) {
      const int y = y0 + ph * i / 4;
      cv::line(img, {x0, y}, {x0 + pw, y}, grid, 1);
      cv::putText(img, std::to_string(100 - 25 * i), {x0 - 32, y + 4}, cv::FONT_HERSHEY_SIMPLEX, 0.4, axis, 1,
                  cv::LINE_AA);
    }
    cv::rectangle(img, {x0, y0}, {x0 + pw, y0 + ph}, axis, 1);
    cv::putText(img, rooms[k] + ": SPL (%) by day", {x0, y0 - 10}, cv::FONT_HERSHEY_SIMPLEX, 0.5, axis, 1, cv::LINE_AA);
    for (int d = 0; d <= days; ++d)
      cv::putText(img, std::to_string(d), {x0 + pw * d / days - 4, y0 + ph + 16}, cv::FONT_HERSHEY_SIMPLEX, 0.4, axis,
                  1, cv::LINE_AA);
    for (size_t m = 0; m < memory_methods().size(); ++m) {
      const auto& s = r.scores.at(memory_methods()[m]).at(rooms[k]);
      auto at = [&](size_t d) {
        return cv::Point(x0 + pw * static_cast<int>(d) / days, y0 + ph - static_cast<int>(s[d].spl * ph));
      };
      for (size_t d = 0; d < s.size(); ++d) {
        cv::circle(img, at(d), 3, colors[m], cv::FILLED, cv::LINE_AA);
        if (d > 0) cv::line(img, at(d - 1), at(d), colors[m], 2, cv::LINE_AA);
      }
    }
  }
  for (size_t m = 0; m < memory_methods().size(); ++m) {
    const int x = left + static_cast<int>(m) * 200;
    cv::line(img, {x, 22}, {x + 24, 22}, colors[m], 2, cv::LINE_AA);
    cv::putText(img, memory_methods()[m], {x + 30, 26}, cv::FONT_HERSHEY_SIMPLEX, 0.5, colors[m], 1, cv::LINE_AA);
  }
  std::vector<uchar> bytes;
  if (!cv::imencode(".png", img, bytes)) throw Error(png + ": cannot encode the memory chart as PNG");
  write_file_atomically(png, std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size()));
}

}  // namespace gnnav::eval
