#include "gnnav/eval/goal_benchmark.h"

#include <chrono>
#include <cstdio>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/common/text_lines.h"

namespace gnnav::eval {

std::string goal_task(const std::string& action, const std::string& subject) {
  if (action == "contain") return subject == "hand" ? "delivery" : "pick_and_place";
  return action;
}

const std::vector<std::string>& goal_tasks() {
  static const std::vector<std::string> tasks = {"clean", "cook", "cut", "pick_and_place", "delivery"};
  return tasks;
}

namespace {

std::vector<std::string_view> split_on_tabs(std::string_view line) {
  std::vector<std::string_view> out;
  size_t b = 0;
  for (size_t t; (t = line.find('\t', b)) != std::string_view::npos; b = t + 1) out.push_back(line.substr(b, t - b));
  out.push_back(line.substr(b));
  return out;
}

GoalCase case_of(std::string_view line, size_t no, const std::string& name) {
  const auto f = split_on_tabs(line);
  auto fail = [&](const std::string& what) { throw Error(name + ": line " + std::to_string(no) + ": " + what); };
  if (f.size() != 4)
    fail("expected sentence<TAB>action<TAB>object<TAB>subject, found " + std::to_string(f.size()) + " fields");
  for (const auto& field : f)
    if (field.empty()) fail("expected four non-empty fields");
  GoalCase c{std::string(f[0]), std::string(f[1]), std::string(f[2]), std::string(f[3]), no};
  if (c.action != "clean" && c.action != "cook" && c.action != "cut" && c.action != "contain")
    fail("expected an action of clean, cook, cut or contain, found \"" + c.action + "\"");
  return c;
}

void add(GoalScore& s, const GoalCase& c, const runtime::Goal& g) {
  ++s.cases;
  s.action += g.action == c.action;
  s.object += g.object == c.object;
  s.subject += g.subject == c.subject;
  s.exact += g.action == c.action && g.object == c.object && g.subject == c.subject;
}

void score_json(JsonWriter& j, const GoalScore& s) {
  j.begin_object().field("cases", s.cases).field("exact", s.rate(s.exact)).field("action", s.rate(s.action));
  j.field("object", s.rate(s.object)).field("subject", s.rate(s.subject)).end_object();
}

}  // namespace

std::vector<GoalCase> parse_goal_cases(std::string_view text, const std::string& name) {
  std::vector<GoalCase> out;
  for_each_line(text, [&](std::string_view line, size_t no) {
    if (line.empty() || line.front() == '#') return;
    out.push_back(case_of(line, no, name));
  });
  if (out.empty()) throw Error(name + ": no sentences (expected lines of sentence<TAB>action<TAB>object<TAB>subject)");
  return out;
}

std::vector<GoalCase> read_goal_cases(const std::filesystem::path& path) {
  return parse_goal_cases(read_whole_file(path), path.string());
}

GoalBenchmarkReport run_goal_benchmark(runtime::GoalParser& parser, const std::vector<GoalCase>& cases,
                                       const std::string& set) {
  const auto start = std::chrono::steady_clock::now();
  GoalBenchmarkReport r;
  r.set = set;
  for (const auto& t : goal_tasks()) r.tasks[t];
  for (const auto& c : cases) {
    const runtime::Goal g = parser.parse(c.text);
    add(r.tasks[goal_task(c.action, c.subject)], c, g);
    add(r.overall, c, g);
    if (g.sgl() != c.goal()) r.misses.push_back({c, g});
  }
  r.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return r;
}

std::string goal_benchmark_json(const GoalBenchmarkReport& r) {
  JsonWriter j;
  j.begin_object().field("set", r.set).key("tasks").begin_object();
  for (const auto& t : goal_tasks()) {
    j.key(t);
    score_json(j, r.tasks.at(t));
  }
  j.end_object().key("overall");
  score_json(j, r.overall);
  j.key("misses").begin_array();
  for (const auto& m : r.misses)
    j.begin_object()
        .field("line", static_cast<int64_t>(m.expected.line))
        .field("sentence", m.expected.text)
        .field("expected", m.expected.goal())
        .field("got", m.got.sgl())
        .end_object();
  j.end_array().field("seconds", r.seconds).end_object();
  return j.str() + "\n";
}

std::string goal_benchmark_markdown(const GoalBenchmarkReport& r) {
  std::string md = "# Goal parsing: exact goal and each slot, per task (%)\n\nSet " + r.set + ".\n\n";
  md += "| task | cases | exact goal | action | object | subject |\n| --- | --- | --- | --- | --- | --- |\n";
  char buf[256];
  auto row = [&](const std::string& name, const GoalScore& s) {
    std::snprintf(buf, sizeof buf, "| %s | %d | %.1f | %.1f | %.1f | %.1f |\n", name.c_str(), s.cases,
                  100 * s.rate(s.exact), 100 * s.rate(s.action), 100 * s.rate(s.object), 100 * s.rate(s.subject));
    md += buf;
  };
  for (const auto& t : goal_tasks()) row(t, r.tasks.at(t));
  row("overall", r.overall);
  md += "\n" + std::to_string(r.misses.size()) + " misses:\n\n";
  for (const auto& m : r.misses)
    md += "- \"" + m.expected.text + "\": expected `" + m.expected.goal() + "`, got `" + m.got.sgl() + "`\n";
  return md;
}

}  // namespace gnnav::eval
