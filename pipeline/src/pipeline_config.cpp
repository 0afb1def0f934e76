#include "gnnav/pipeline/pipeline_config.h"

#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <set>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/text_lines.h"

namespace gnnav::pipeline {
namespace fs = std::filesystem;

namespace {

// Errors point at a node: FILE:LINE:COL (1-based, as editors count).
class Reader {
 public:
  Reader(fs::path file) : file_(std::move(file)), dir_(file_.parent_path()) {}

  Error error(const YAML::Mark& m, const std::string& what) const {
    if (m.is_null()) return Error(file_.string() + ": " + what);
    return Error(file_.string() + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1) + ": " + what);
  }

  const YAML::Node& map(const YAML::Node& n, const std::string& what) const {
    if (!n.IsMap()) throw error(n.Mark(), what + ": expected a mapping of key: value");
    return n;
  }

  std::string scalar(const YAML::Node& n, const std::string& what) const {
    if (!n.IsScalar()) throw error(n.Mark(), what + ": expected a single value (a string or a number)");
    return n.Scalar();
  }

  bool boolean(const YAML::Node& n, const std::string& what) const {
    const std::string s = scalar(n, what);
    if (s == "true" || s == "yes" || s == "on") return true;
    if (s == "false" || s == "no" || s == "off") return false;
    throw error(n.Mark(), what + ": expected true or false, got '" + s + "'");
  }

  fs::path path(const YAML::Node& n, const std::string& what) const {
    const std::string s = scalar(n, what);
    if (s.empty()) throw error(n.Mark(), what + ": expected a path, got an empty value");
    const fs::path p(s);
    return p.is_absolute() || dir_.empty() ? p : dir_ / p;
  }

  std::vector<fs::path> paths(const YAML::Node& n, const std::string& what) const {
    std::vector<fs::path> out;
    if (n.IsSequence()) {
      for (const auto& e : n) out.push_back(path(e, what));
    } else {
      out.push_back(path(n, what));
    }
    if (out.empty()) throw error(n.Mark(), what + ": expected at least one path");
    return out;
  }

  // Every key of `n` must be one of `known`.
  void keys(const YAML::Node& n, const std::string& what, std::initializer_list<const char*> known) const {
    for (const auto& kv : n) {
      const std::string k = scalar(kv.first, what + " key");
      if (std::none_of(known.begin(), known.end(), [&](const char* x) { return k == x; })) {
        std::string list;
        for (const char* x : known) list += (list.empty() ? "" : ", ") + std::string(x);
        throw error(kv.first.Mark(), what + ": unknown key '" + k + "' (expected one of: " + list + ")");
      }
    }
  }

 private:
  fs::path file_, dir_;
};

// Option names written as one string of words, in order.
std::vector<std::string> option_list(std::string_view words) {
  std::vector<std::string> out;
  for (std::string_view w : split(words, ' ')) out.emplace_back(w);
  return out;
}
std::set<std::string> option_words(std::string_view words) {
  const std::vector<std::string> list = option_list(words);
  return {list.begin(), list.end()};
}

const std::set<std::string>& graph_option_names() {
  // `gnnav graph`'s options a config may set.
  static const std::set<std::string> names = option_words(
      "map vocab category-key no-singularize no-join-compounds no-camel-split merge-same-things min-category-count "
      "predicates min-count edge-rule merge split seed threads strict");
  return names;
}

}  // namespace

const std::vector<std::string>& pipeline_train_options() {
  static const std::vector<std::string> names = option_list(
      "epochs patience supervision-ratio seed threads lr weight-decay beta1 beta2 adam-eps features learned-dim "
      "predictor hidden heads channels out-channels dropout attention-dropout heuristics checkpoint-every "
      "support-hidden support-dropout support-weight support-any-weight support-kind-weight support-recipe "
      "support-affinity-weight support-affinity-norm support-holder-fill support-holder-power support-named-weight");
  return names;
}

namespace {

// name:, out: and embeddings:, the keys outside any section.
void parse_config_header(const Reader& r, const YAML::Node& root, PipelineConfig& c) {
  if (root["name"]) {
    c.name = r.scalar(root["name"], "name");
    if (c.name.empty() || c.name.find('/') != std::string::npos)
      throw r.error(root["name"].Mark(), "name: expected a non-empty name without '/'");
  }
  if (root["out"]) c.out = r.path(root["out"], "out");
  if (root["embeddings"]) c.embeddings = r.path(root["embeddings"], "embeddings");
}

PipelineConfig::GraphSource parse_graph_source(const Reader& r, const YAML::Node& g, const std::string& source) {
  if (source == "sample") return PipelineConfig::GraphSource::kSample;
  if (source == "vg") return PipelineConfig::GraphSource::kVg;
  if (source == "counts") return PipelineConfig::GraphSource::kCounts;
  throw r.error(g["source"].Mark(), "graph.source: expected sample, vg or counts, got '" + source + "'");
}

void parse_graph_options(const Reader& r, const YAML::Node& o, PipelineConfig& c) {
  r.map(o, "graph.options");
  for (const auto& kv : o) {
    const std::string k = r.scalar(kv.first, "graph.options key");
    if (!graph_option_names().count(k))
      throw r.error(kv.first.Mark(), "graph.options: '" + k + "' is not a gnnav graph option");
    c.graph_options[k] = r.scalar(kv.second, "graph.options." + k);
  }
}

void parse_graph_section(const Reader& r, const YAML::Node& g, PipelineConfig& c) {
  r.map(g, "graph");
  r.keys(g, "graph",
         {"source", "files", "object_aliases", "predicate_aliases", "synsets", "extra_categories", "options"});
  const std::string source = g["source"] ? r.scalar(g["source"], "graph.source") : "sample";
  c.graph_source = parse_graph_source(r, g, source);
  if (g["files"]) c.graph_files = r.paths(g["files"], "graph.files");
  if (c.graph_source != PipelineConfig::GraphSource::kSample && c.graph_files.empty())
    throw r.error(g.Mark(), "graph: source " + source + " needs files: [...]");
  if (c.graph_source == PipelineConfig::GraphSource::kSample && !c.graph_files.empty())
    throw r.error(g["files"].Mark(), "graph.files: the embedded sample takes no files (set source: vg or counts)");
  if (g["object_aliases"]) c.object_aliases = r.path(g["object_aliases"], "graph.object_aliases");
  if (g["synsets"]) c.graph_synsets = r.path(g["synsets"], "graph.synsets");
  if (g["extra_categories"]) c.extra_categories = r.path(g["extra_categories"], "graph.extra_categories");
  if (g["predicate_aliases"]) c.predicate_aliases = r.path(g["predicate_aliases"], "graph.predicate_aliases");
  if (const YAML::Node o = g["options"]) parse_graph_options(r, o, c);
}

// A key of train: or sweep:, which must name a `gnnav train` option.
std::string train_option_key(const Reader& r, const YAML::Node& key, const std::string& what) {
  const auto& names = pipeline_train_options();
  const std::string k = r.scalar(key, what + " key");
  if (std::find(names.begin(), names.end(), k) == names.end())
    throw r.error(key.Mark(), what + ": '" + k + "' is not a gnnav train option (see gnnav train --help)");
  return k;
}

void parse_train_section(const Reader& r, const YAML::Node& t, PipelineConfig& c) {
  r.map(t, "train");
  for (const auto& kv : t) c.train[train_option_key(r, kv.first, "train")] = r.scalar(kv.second, "train value");
}

void parse_sweep_section(const Reader& r, const YAML::Node& s, PipelineConfig& c) {
  r.map(s, "sweep");
  for (const auto& kv : s) {
    const std::string k = train_option_key(r, kv.first, "sweep");
    if (c.train.count(k)) throw r.error(kv.first.Mark(), "sweep: '" + k + "' is also fixed under train:");
    if (!kv.second.IsSequence() || kv.second.size() == 0)
      throw r.error(kv.second.Mark(), "sweep." + k + ": expected a list of values, e.g. [1, 2, 3]");
    std::vector<std::string> values;
    for (const auto& v : kv.second) values.push_back(r.scalar(v, "sweep." + k + " value"));
    c.sweep.emplace_back(k, std::move(values));
  }
}

void parse_evaluate_section(const Reader& r, const YAML::Node& e, PipelineConfig& c) {
  r.map(e, "evaluate");
  r.keys(e, "evaluate", {"thor"});
  if (e["thor"]) c.thor = r.path(e["thor"], "evaluate.thor");
}

void parse_search_section(const Reader& r, const YAML::Node& s, PipelineConfig& c) {
  r.map(s, "search");
  r.keys(s, "search", {"scene", "reachable", "target"});
  for (const char* k : {"scene", "target"})
    if (!s[k]) throw r.error(s.Mark(), std::string("search: needs ") + k + ":");
  c.search.scene = r.path(s["scene"], "search.scene");
  c.search.target = r.scalar(s["target"], "search.target");
  c.search.reachable = s["reachable"]
                           ? r.path(s["reachable"], "search.reachable")
                           : c.search.scene.parent_path().parent_path() / "reachable" / c.search.scene.filename();
}

void parse_home_search_section(const Reader& r, const YAML::Node& s, PipelineConfig& c) {
  r.map(s, "home_search");
  r.keys(s, "home_search", {"home", "data", "target"});
  for (const char* k : {"home", "data", "target"})
    if (!s[k]) throw r.error(s.Mark(), std::string("home_search: needs ") + k + ":");
  const std::string home = r.scalar(s["home"], "home_search.home");
  int n = 0;
  if (home.empty() || home.size() > 2 || home.find_first_not_of("0123456789") != std::string::npos ||
      (n = std::stoi(home)) < 1 || n > 30)
    throw r.error(s["home"].Mark(), "home_search.home: expected a home from 1 to 30, got '" + home + "'");
  c.home_search.home = n;
  c.home_search.data = r.path(s["data"], "home_search.data");
  c.home_search.target = r.scalar(s["target"], "home_search.target");
}

void parse_plan_section(const Reader& r, const YAML::Node& p, PipelineConfig& c) {
  r.map(p, "plan");
  r.keys(p, "plan", {"scene", "instruction", "goal_parser", "templates", "open_containers"});
  for (const char* k : {"scene", "instruction"})
    if (!p[k]) throw r.error(p.Mark(), std::string("plan: needs ") + k + ":");
  c.plan.scene = r.path(p["scene"], "plan.scene");
  c.plan.instruction = r.scalar(p["instruction"], "plan.instruction");
  if (p["goal_parser"]) c.plan.goal_parser = r.path(p["goal_parser"], "plan.goal_parser");
  if (p["templates"]) c.plan.templates = r.path(p["templates"], "plan.templates");
  if (p["open_containers"]) c.plan.open_containers = r.boolean(p["open_containers"], "plan.open_containers");
}

}  // namespace

PipelineConfig parse_pipeline_config(const std::string& text, const fs::path& file) {
  const Reader r(file);
  YAML::Node root;
  try {
    root = YAML::Load(text);
  } catch (const YAML::Exception& e) {
    throw r.error(e.mark, "not valid YAML: " + e.msg);
  }
  PipelineConfig c;
  if (root.IsNull()) return c;  // an empty file: every default
  try {
    r.map(root, "the config");
    r.keys(root, "the config",
           {"name", "out", "graph", "embeddings", "train", "sweep", "evaluate", "search", "home_search", "plan"});
    parse_config_header(r, root, c);
    if (const YAML::Node g = root["graph"]) parse_graph_section(r, g, c);
    if (const YAML::Node t = root["train"]) parse_train_section(r, t, c);
    if (const YAML::Node s = root["sweep"]) parse_sweep_section(r, s, c);
    if (const YAML::Node e = root["evaluate"]) parse_evaluate_section(r, e, c);
    if (const YAML::Node s = root["search"]) parse_search_section(r, s, c);
    if (const YAML::Node h = root["home_search"]) parse_home_search_section(r, h, c);
    if (const YAML::Node p = root["plan"]) parse_plan_section(r, p, c);
  } catch (const YAML::Exception& e) {
    throw r.error(e.mark, e.msg);
  }
  return c;
}

PipelineConfig load_pipeline_config(const fs::path& file) { return parse_pipeline_config(read_whole_file(file), file); }

std::vector<PipelineRun> expand_sweep(const PipelineConfig& c, size_t max_runs) {
  size_t total = 1;
  for (const auto& [k, v] : c.sweep) {
    total *= v.size();
    if (total > max_runs)
      throw Error("the sweep has more than " + std::to_string(max_runs) + " runs; split it into several jobs");
  }
  std::vector<PipelineRun> runs;
  for (size_t i = 0; i < total; ++i) {
    PipelineRun run;
    size_t rest = i;
    // The last key varies fastest.
    std::vector<std::pair<std::string, std::string>> chosen(c.sweep.size());
    for (size_t k = c.sweep.size(); k-- > 0;) {
      const auto& [key, values] = c.sweep[k];
      chosen[k] = {key, values[rest % values.size()]};
      rest /= values.size();
    }
    for (const auto& [key, value] : chosen) {
      run.options[key] = value;
      run.name += (run.name.empty() ? "" : ",") + key + "=" + value;
    }
    if (run.name.empty()) run.name = "default";
    runs.push_back(std::move(run));
  }
  return runs;
}

}  // namespace gnnav::pipeline
