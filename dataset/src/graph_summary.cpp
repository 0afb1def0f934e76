#include "gnnav/dataset/graph_summary.h"

#include <algorithm>
#include <utility>

#include "gnnav/common/error.h"
#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"

namespace gnnav::dataset {

namespace {

// The degree statistics: min, max, mean, median, p90, isolated nodes and the ten most connected.
GraphSummary::Degree degree_statistics(const CooccurrenceGraph& g) {
  const uint64_t n = g.num_nodes(), e = g.num_edges();
  std::vector<uint32_t> deg(n);
  for (uint32_t u = 0; u < n; ++u) deg[u] = g.degree(u);
  std::vector<uint32_t> sorted = deg;
  std::sort(sorted.begin(), sorted.end());
  auto quantile = [&](double q) -> uint64_t {
    if (sorted.empty()) return 0;
    return sorted[std::min<size_t>(sorted.size() - 1,
                                   static_cast<size_t>(q * static_cast<double>(sorted.size() - 1) + 0.5))];
  };
  GraphSummary::Degree d;
  d.min = sorted.empty() ? 0 : sorted.front();
  d.max = sorted.empty() ? 0 : sorted.back();
  d.mean = n > 0 ? 2.0 * static_cast<double>(e) / static_cast<double>(n) : 0.0;
  d.median = quantile(0.5);
  d.p90 = quantile(0.9);
  d.isolated = static_cast<uint64_t>(std::count(deg.begin(), deg.end(), 0u));
  std::vector<uint32_t> order(n);
  for (uint32_t u = 0; u < n; ++u) order[u] = u;
  std::partial_sort(order.begin(), order.begin() + std::min<uint64_t>(10, n), order.end(),
                    [&](uint32_t a, uint32_t b) { return deg[a] != deg[b] ? deg[a] > deg[b] : a < b; });
  for (uint64_t i = 0; i < std::min<uint64_t>(10, n); ++i) d.top.push_back({g.categories[order[i]], deg[order[i]]});
  return d;
}

GraphSummary::Split split_sizes(const LinkSplit& s) {
  return {s.train_fraction,       s.val_fraction,     s.test_fraction,     s.seed,
          s.train_edges.size(),   s.val_edges.size(), s.test_edges.size(), s.val_negatives.size(),
          s.test_negatives.size()};
}

void write_skipped(JsonWriter& j, const SkipCounts& skipped) {
  j.key("skipped").begin_object().field("total", skipped.total()).key("reasons").begin_object();
  for (size_t i = 0; i < static_cast<size_t>(SkipReason::kCount); ++i)
    j.field(skip_reason_name(static_cast<SkipReason>(i)), skipped.by_reason[i]);
  j.end_object().end_object();
}

void write_degree(JsonWriter& j, const GraphSummary::Degree& d) {
  j.key("degree").begin_object();
  j.field("min", d.min).field("max", d.max).field("mean", d.mean);
  j.field("median", d.median).field("p90", d.p90).field("isolated", d.isolated);
  j.key("top").begin_array();
  for (const auto& t : d.top) j.begin_object().field("category", t.category).field("degree", t.degree).end_object();
  j.end_array().end_object();
}

void write_split(JsonWriter& j, const GraphSummary::Split& s) {
  j.key("split").begin_object();
  j.field("train", s.train).field("val", s.val).field("test", s.test).field("seed", s.seed);
  j.field("train_edges", s.train_edges).field("val_edges", s.val_edges).field("test_edges", s.test_edges);
  j.field("val_negatives", s.val_negatives).field("test_negatives", s.test_negatives);
  j.end_object();
}

void write_sources(JsonWriter& j, const std::vector<SourceSummary>& sources) {
  j.key("sources").begin_array();
  for (const auto& src : sources) {
    j.begin_object().field("path", src.path).field("kind", src.kind).field("bytes", src.bytes);
    if (src.kind == "counts")
      j.field("rows", src.rows);
    else
      j.field("images", src.images);
    j.field("relationships", src.relationships).field("seconds", src.seconds).end_object();
  }
  j.end_array();
}

// The readers' checks: a key of the schema that is missing or of another type names the file.
uint64_t summary_count(const JsonValue& v, std::string_view key, const std::string& file) {
  return static_cast<uint64_t>(v.required_number(key, file));
}

const JsonValue& summary_member(const JsonValue& v, std::string_view key, const std::string& file, JsonValue::Type type,
                                const char* type_name) {
  const JsonValue& m = v.required(key, file);
  if (!m.is(type))
    throw Error(file + ": byte " + std::to_string(m.offset()) + ": \"" + std::string(key) + "\" is not " + type_name);
  return m;
}

const JsonValue& summary_object(const JsonValue& v, std::string_view key, const std::string& file) {
  return summary_member(v, key, file, JsonValue::Type::kObject, "an object");
}

std::string summary_string(const JsonValue& v, std::string_view key, const std::string& file) {
  return summary_member(v, key, file, JsonValue::Type::kString, "a string").string();
}

SkipCounts read_skipped(const JsonValue& doc, const std::string& file) {
  const JsonValue& skipped = summary_object(doc, "skipped", file);
  summary_count(skipped, "total", file + " (skipped)");  // the sum of the reasons; required all the same
  const JsonValue& reasons = summary_object(skipped, "reasons", file + " (skipped)");
  SkipCounts s;
  for (size_t i = 0; i < static_cast<size_t>(SkipReason::kCount); ++i)
    s.by_reason[i] = summary_count(reasons, skip_reason_name(static_cast<SkipReason>(i)), file + " (skipped.reasons)");
  return s;
}

GraphSummary::Degree read_degree(const JsonValue& doc, const std::string& file) {
  const JsonValue& v = summary_object(doc, "degree", file);
  const std::string name = file + " (degree)";
  GraphSummary::Degree d;
  d.min = summary_count(v, "min", name);
  d.max = summary_count(v, "max", name);
  d.mean = v.required_number("mean", name);
  d.median = summary_count(v, "median", name);
  d.p90 = summary_count(v, "p90", name);
  d.isolated = summary_count(v, "isolated", name);
  const auto& top = summary_member(v, "top", name, JsonValue::Type::kArray, "an array").array();
  for (size_t i = 0; i < top.size(); ++i) {
    const std::string at = file + " (degree.top[" + std::to_string(i) + "])";
    d.top.push_back({summary_string(top[i], "category", at), summary_count(top[i], "degree", at)});
  }
  return d;
}

GraphSummary::Split read_split(const JsonValue& doc, const std::string& file) {
  const JsonValue& v = summary_object(doc, "split", file);
  const std::string name = file + " (split)";
  GraphSummary::Split s;
  s.train = v.required_number("train", name);
  s.val = v.required_number("val", name);
  s.test = v.required_number("test", name);
  s.seed = summary_count(v, "seed", name);
  s.train_edges = summary_count(v, "train_edges", name);
  s.val_edges = summary_count(v, "val_edges", name);
  s.test_edges = summary_count(v, "test_edges", name);
  s.val_negatives = summary_count(v, "val_negatives", name);
  s.test_negatives = summary_count(v, "test_negatives", name);
  return s;
}

std::vector<SourceSummary> read_sources(const JsonValue& doc, const std::string& file) {
  const auto& list = summary_member(doc, "sources", file, JsonValue::Type::kArray, "an array").array();
  std::vector<SourceSummary> sources;
  for (size_t i = 0; i < list.size(); ++i) {
    const JsonValue& v = list[i];
    const std::string name = file + " (sources[" + std::to_string(i) + "])";
    SourceSummary src{summary_string(v, "path", name), summary_string(v, "kind", name),
                      summary_count(v, "bytes", name)};
    (src.kind == "counts" ? src.rows : src.images) = summary_count(v, src.kind == "counts" ? "rows" : "images", name);
    src.relationships = summary_count(v, "relationships", name);
    src.seconds = v.required_number("seconds", name);
    sources.push_back(std::move(src));
  }
  return sources;
}

// "excluded", "predicates", "names" and "edge_rule": the small sections of plain fields.
void read_count_sections(const JsonValue& doc, const std::string& file, GraphSummary& s) {
  const JsonValue& ex = summary_object(doc, "excluded", file);
  const std::string ex_name = file + " (excluded)";
  s.excluded = {summary_count(ex, "predicate_not_counted", ex_name), summary_count(ex, "self_pair", ex_name),
                summary_count(ex, "rare_category", ex_name), summary_count(ex, "out_of_vocabulary", ex_name)};
  const JsonValue& pr = summary_object(doc, "predicates", file);
  const std::string pr_name = file + " (predicates)";
  s.predicates = {summary_string(pr, "selection", pr_name), summary_count(pr, "counted", pr_name),
                  summary_count(pr, "raw_forms", pr_name)};
  const JsonValue& nm = summary_object(doc, "names", file);
  const std::string nm_name = file + " (names)";
  s.names = {summary_count(nm, "raw", nm_name), summary_count(nm, "merged_into_other_forms", nm_name),
             summary_count(nm, "same_thing_merges", nm_name)};
  const JsonValue& er = summary_object(doc, "edge_rule", file);
  const std::string er_name = file + " (edge_rule)";
  s.edge_rule = {summary_string(er, "rule", er_name), summary_count(er, "min_count", er_name)};
}

}  // namespace

GraphSummary summarise_graph_build(const GraphBuildResult& result, const GraphBuildOptions& options,
                                   uint64_t peak_rss) {
  const CooccurrenceGraph& g = result.graph;
  const GraphBuildSummary& s = result.summary;
  const uint64_t n = g.num_nodes(), e = g.num_edges();
  GraphSummary out;
  out.images = s.images;
  out.relationships = s.relationships;
  out.skipped = s.skipped;
  out.excluded = {s.excluded_predicate, s.excluded_self_pair, s.excluded_rare, s.excluded_vocabulary};
  out.counted_relationships = s.counted;
  out.degree = degree_statistics(g);
  out.categories = n;
  out.connected_categories = n - out.degree.isolated;
  out.edges = e;
  out.density = n > 1 ? 2.0 * static_cast<double>(e) / (static_cast<double>(n) * static_cast<double>(n - 1)) : 0.0;
  out.predicates = {options.predicates, g.predicates.size(), s.raw_predicates};
  out.names = {s.raw_names, s.merged_names, s.merged_categories};
  out.edge_rule = {options.edge_rule == GraphBuildOptions::EdgeRule::kAny ? "any" : "total", options.min_count};
  out.split = split_sizes(g.split);
  out.sources = s.sources;
  out.input_bytes = s.input_bytes;
  out.read_seconds = s.read_seconds;
  out.seconds = s.total_seconds;
  out.read_mb_per_s = s.read_seconds > 0 ? static_cast<double>(s.input_bytes) / 1e6 / s.read_seconds : 0.0;
  out.peak_rss_bytes = peak_rss;
  return out;
}

std::string GraphSummary::to_json() const {
  JsonWriter j;
  j.begin_object();
  j.field("images", images).field("relationships", relationships);
  write_skipped(j, skipped);
  j.key("excluded").begin_object();
  j.field("predicate_not_counted", excluded.predicate_not_counted).field("self_pair", excluded.self_pair);
  j.field("rare_category", excluded.rare_category).field("out_of_vocabulary", excluded.out_of_vocabulary);
  j.end_object();
  j.field("counted_relationships", counted_relationships);
  j.field("categories", categories).field("connected_categories", connected_categories).field("edges", edges);
  j.field("density", density);
  write_degree(j, degree);
  j.key("predicates").begin_object();
  j.field("selection", predicates.selection).field("counted", predicates.counted);
  j.field("raw_forms", predicates.raw_forms).end_object();
  j.key("names").begin_object().field("raw", names.raw).field("merged_into_other_forms", names.merged_into_other_forms);
  j.field("same_thing_merges", names.same_thing_merges).end_object();
  j.key("edge_rule").begin_object();
  j.field("rule", edge_rule.rule).field("min_count", edge_rule.min_count);
  j.end_object();
  write_split(j, split);
  write_sources(j, sources);
  j.field("input_bytes", input_bytes).field("read_seconds", read_seconds).field("seconds", seconds);
  j.field("read_mb_per_s", read_mb_per_s);
  j.field("peak_rss_bytes", peak_rss_bytes);
  j.end_object();
  return j.str();
}

GraphSummary GraphSummary::from_json(std::string_view text, const std::string& file_name) {
  const JsonValue doc = JsonValue::parse(text, file_name);
  GraphSummary s;
  s.images = summary_count(doc, "images", file_name);
  s.relationships = summary_count(doc, "relationships", file_name);
  s.skipped = read_skipped(doc, file_name);
  s.counted_relationships = summary_count(doc, "counted_relationships", file_name);
  s.categories = summary_count(doc, "categories", file_name);
  s.connected_categories = summary_count(doc, "connected_categories", file_name);
  s.edges = summary_count(doc, "edges", file_name);
  s.density = doc.required_number("density", file_name);
  s.degree = read_degree(doc, file_name);
  read_count_sections(doc, file_name, s);
  s.split = read_split(doc, file_name);
  s.sources = read_sources(doc, file_name);
  s.input_bytes = summary_count(doc, "input_bytes", file_name);
  s.read_seconds = doc.required_number("read_seconds", file_name);
  s.seconds = doc.required_number("seconds", file_name);
  s.read_mb_per_s = doc.required_number("read_mb_per_s", file_name);
  s.peak_rss_bytes = summary_count(doc, "peak_rss_bytes", file_name);
  return s;
}

}  // namespace gnnav::dataset
