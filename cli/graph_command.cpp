// gnnav graph: build the co-occurrence graph; gnnav graph inspect: look inside one.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "command_table.h"
#include "commands.h"
#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/common/process_stats.h"
#include "gnnav/dataset/graph_builder.h"
#include "gnnav/dataset/graph_file.h"
#include "gnnav/dataset/graph_summary.h"
#include "gnnav/dataset/link_split.h"

namespace gnnav::cli {

namespace {

struct GraphArgs {
  dataset::GraphBuildOptions build;
  std::string out;
  std::string split = "0.85/0.05/0.10";
  std::string key = "name", rule = "any", merge = "max";
  bool no_singularize = false, no_join = false, no_camel = false, quiet = false, sample = false, vg150_sample = false;
};

struct InspectArgs {
  std::string file, category;
  size_t top = 15;
  bool json = false, edges = false;
};

void run_build(GraphArgs& a) {
  if (a.out.empty()) throw Error("gnnav graph: --out DIR is required (see gnnav graph --help)");
  auto& o = a.build;
  const auto f = dataset::parse_split_fractions(a.split);
  o.split_train = f[0];
  o.split_val = f[1];
  o.split_test = f[2];
  o.category_key = a.key == "synset" ? dataset::GraphBuildOptions::CategoryKey::kSynset
                                     : dataset::GraphBuildOptions::CategoryKey::kName;
  o.edge_rule =
      a.rule == "total" ? dataset::GraphBuildOptions::EdgeRule::kTotal : dataset::GraphBuildOptions::EdgeRule::kAny;
  o.merge =
      a.merge == "sum" ? dataset::GraphBuildOptions::MergePolicy::kSum : dataset::GraphBuildOptions::MergePolicy::kMax;
  o.names.singularize = !a.no_singularize;
  o.names.join_compounds = !a.no_join;
  o.names.split_camel_case = !a.no_camel;
  o.progress = !a.quiet;
  o.use_embedded_sample = a.sample;
  o.use_embedded_vg150 = a.vg150_sample;
  if (o.vg_files.empty() && o.count_files.empty() && !a.sample && !a.vg150_sample && !a.quiet)
    std::fprintf(stderr,
                 "gnnav graph: no --vg or --counts given: using the embedded default (the household sample and the "
                 "VG150 spatial counts)\n");

  dataset::GraphBuildResult r = dataset::build_cooccurrence_graph(o);
  const std::string graph_bytes = dataset::serialize_graph(r.graph);
  const std::string summary = dataset::summarise_graph_build(r, o, peak_rss_bytes()).to_json();
  OutputDir out(a.out);
  out.add("graph.gnng", graph_bytes);
  out.add("summary.json", summary);
  out.add("categories.tsv", r.categories_tsv);
  out.add("predicates.tsv", r.predicates_tsv);
  out.commit();
  if (!a.quiet) {
    const auto& s = r.summary;
    std::printf("%llu images, %llu relationships (%llu skipped, %llu counted) -> %u categories, %u edges\n",
                static_cast<unsigned long long>(s.images), static_cast<unsigned long long>(s.relationships),
                static_cast<unsigned long long>(s.skipped.total()), static_cast<unsigned long long>(s.counted),
                r.graph.num_nodes(), r.graph.num_edges());
    std::printf("split %zu/%zu/%zu edges (train/val/test), seed %llu\n", r.graph.split.train_edges.size(),
                r.graph.split.val_edges.size(), r.graph.split.test_edges.size(),
                static_cast<unsigned long long>(r.graph.split.seed));
    std::printf("read %.1f MB in %.2f s; wrote %s/{graph.gnng, summary.json, categories.tsv, predicates.tsv}\n",
                static_cast<double>(s.input_bytes) / 1e6, s.total_seconds, a.out.c_str());
  }
}

// The category --category names, if any; an unknown one fails with the names that contain it.
std::optional<uint32_t> inspected_category(const dataset::CooccurrenceGraph& g, const InspectArgs& a) {
  if (a.category.empty()) return std::nullopt;
  std::optional<uint32_t> cat = g.find_category(a.category);
  if (!cat) {
    std::string near;
    for (uint32_t u = 0; u < g.num_nodes() && near.size() < 200; ++u)
      if (g.categories[u].find(a.category) != std::string::npos) near += (near.empty() ? "" : ", ") + g.categories[u];
    throw Error(a.file + ": no category '" + a.category + "'" + (near.empty() ? "" : "; similar: " + near));
  }
  return cat;
}

// Neighbours of the chosen category, strongest first: (neighbour, edge).
std::vector<std::pair<uint32_t, uint32_t>> strongest_neighbours(const dataset::CooccurrenceGraph& g,
                                                                std::optional<uint32_t> cat) {
  std::vector<std::pair<uint32_t, uint32_t>> nbrs;
  if (cat) {
    for (uint64_t k = g.row_begin[*cat]; k < g.row_begin[*cat + 1]; ++k) nbrs.emplace_back(g.col[k], g.entry_edge[k]);
    std::stable_sort(nbrs.begin(), nbrs.end(),
                     [&](const auto& x, const auto& y) { return g.edge_total(x.second) > g.edge_total(y.second); });
  }
  return nbrs;
}

// An edge's counts per predicate, largest first.
std::vector<std::pair<std::string, uint64_t>> edge_predicate_counts(const dataset::CooccurrenceGraph& g, uint32_t e) {
  std::vector<std::pair<std::string, uint64_t>> v;
  for (uint64_t k = g.edge_count_begin[e]; k < g.edge_count_begin[e + 1]; ++k)
    v.emplace_back(g.predicates[g.edge_count_predicate[k]], g.edge_count_value[k]);
  std::stable_sort(v.begin(), v.end(), [](const auto& x, const auto& y) { return x.second > y.second; });
  return v;
}

// Every edge with its per-predicate counts, one line per (edge, predicate): for scripts.
void print_edges_tsv(const dataset::CooccurrenceGraph& g) {
  std::string out = "a\tb\tpredicate\tcount\n";
  for (uint32_t e = 0; e < g.num_edges(); ++e)
    for (uint64_t k = g.edge_count_begin[e]; k < g.edge_count_begin[e + 1]; ++k)
      out += g.categories[g.edges[e][0]] + "\t" + g.categories[g.edges[e][1]] + "\t" +
             g.predicates[g.edge_count_predicate[k]] + "\t" + std::to_string(g.edge_count_value[k]) + "\n";
  std::fwrite(out.data(), 1, out.size(), stdout);
}

void print_inspect_json(const dataset::CooccurrenceGraph& g, const InspectArgs& a, std::optional<uint32_t> cat,
                        const std::vector<std::pair<uint32_t, uint32_t>>& nbrs) {
  JsonWriter j;
  j.begin_object()
      .field("file", a.file)
      .field("categories", static_cast<uint64_t>(g.num_nodes()))
      .field("edges", static_cast<uint64_t>(g.num_edges()));
  j.field("predicates", static_cast<uint64_t>(g.predicates.size()));
  j.key("metadata").raw(g.metadata_json);
  j.key("split").begin_object().field("train", static_cast<uint64_t>(g.split.train_edges.size()));
  j.field("val", static_cast<uint64_t>(g.split.val_edges.size()))
      .field("test", static_cast<uint64_t>(g.split.test_edges.size()));
  j.field("seed", g.split.seed).end_object();
  if (cat) {
    j.key("category").begin_object().field("name", g.categories[*cat]).field("frequency", g.category_frequency[*cat]);
    j.field("degree", static_cast<uint64_t>(g.degree(*cat))).key("neighbours").begin_array();
    for (size_t i = 0; i < std::min(a.top, nbrs.size()); ++i) {
      j.begin_object().field("name", g.categories[nbrs[i].first]).field("total", g.edge_total(nbrs[i].second));
      j.key("counts").begin_object();
      for (const auto& [p, c] : edge_predicate_counts(g, nbrs[i].second)) j.field(p, c);
      j.end_object().end_object();
    }
    j.end_array().end_object();
  }
  j.end_object();
  std::fputs(j.str().c_str(), stdout);
}

// The table without --category: the most connected categories.
void print_most_connected(const dataset::CooccurrenceGraph& g, size_t top) {
  std::printf("\n  %-32s %8s %10s\n", "most connected", "degree", "frequency");
  std::vector<uint32_t> order(g.num_nodes());
  for (uint32_t u = 0; u < order.size(); ++u) order[u] = u;
  std::stable_sort(order.begin(), order.end(), [&](uint32_t x, uint32_t y) { return g.degree(x) > g.degree(y); });
  for (size_t i = 0; i < std::min<size_t>(top, order.size()); ++i)
    std::printf("  %-32s %8u %10llu\n", g.categories[order[i]].c_str(), g.degree(order[i]),
                static_cast<unsigned long long>(g.category_frequency[order[i]]));
}

void print_neighbours(const dataset::CooccurrenceGraph& g, uint32_t cat, size_t top,
                      const std::vector<std::pair<uint32_t, uint32_t>>& nbrs) {
  std::printf("\n  %s: frequency %llu, degree %u\n", g.categories[cat].c_str(),
              static_cast<unsigned long long>(g.category_frequency[cat]), g.degree(cat));
  std::printf("  %-28s %8s  %s\n", "neighbour", "total", "by predicate");
  for (size_t i = 0; i < std::min(top, nbrs.size()); ++i) {
    std::string by;
    for (const auto& [p, c] : edge_predicate_counts(g, nbrs[i].second))
      by += (by.empty() ? "" : ", ") + p + " " + std::to_string(c);
    std::printf("  %-28s %8llu  %s\n", g.categories[nbrs[i].first].c_str(),
                static_cast<unsigned long long>(g.edge_total(nbrs[i].second)), by.c_str());
  }
}

void print_inspect_table(const dataset::CooccurrenceGraph& g, const InspectArgs& a, std::optional<uint32_t> cat,
                         const std::vector<std::pair<uint32_t, uint32_t>>& nbrs) {
  const uint32_t n = g.num_nodes();
  std::printf("%s\n  categories %u, edges %u, predicates %zu, density %.5f\n", a.file.c_str(), n, g.num_edges(),
              g.predicates.size(), n > 1 ? 2.0 * g.num_edges() / (static_cast<double>(n) * (n - 1)) : 0.0);
  std::printf("  split: %zu train / %zu val / %zu test edges, %zu + %zu negatives, seed %llu\n",
              g.split.train_edges.size(), g.split.val_edges.size(), g.split.test_edges.size(),
              g.split.val_negatives.size(), g.split.test_negatives.size(),
              static_cast<unsigned long long>(g.split.seed));
  std::printf("  built with %s\n", g.metadata_json.c_str());
  if (cat)
    print_neighbours(g, *cat, a.top, nbrs);
  else
    print_most_connected(g, a.top);
}

void run_inspect(const InspectArgs& a) {
  const dataset::CooccurrenceGraph g = dataset::load_graph(a.file);
  const std::optional<uint32_t> cat = inspected_category(g, a);
  const auto nbrs = strongest_neighbours(g, cat);
  if (a.edges)
    print_edges_tsv(g);
  else if (a.json)
    print_inspect_json(g, a, cat, nbrs);
  else
    print_inspect_table(g, a, cat, nbrs);
}

// --vg, --counts, the embedded sources and --out.
void add_graph_input_options(CLI::App* cmd, GraphArgs& args) {
  auto& o = args.build;
  cmd->add_option("--vg", o.vg_files, "Visual Genome relationships.json (.json, .json.gz or .json.zip); repeatable")
      ->check(CLI::ExistingFile);
  cmd->add_option("--counts", o.count_files, "Pre-counted TSV: subject,predicate,object,count or a,b,count; repeatable")
      ->check(CLI::ExistingFile);
  cmd->add_flag("--sample", args.sample, "Also read the embedded household sample (our own synthetic relationships)");
  cmd->add_flag("--vg150-sample", args.vg150_sample,
                "Also read the embedded VG150 spatial counts (real Visual Genome facts, derived: "
                "dataset/sample/make_vg150_spatial.py)");
  cmd->add_option("--out", args.out, "Output directory (created atomically)");
}

// How raw names become categories: alias lists, mappings, the vocabulary and WordNet's rules.
void add_graph_name_options(CLI::App* cmd, GraphArgs& args) {
  auto& o = args.build;
  cmd->add_option("--object-aliases", o.object_alias_files,
                  "Object alias list, 'canonical,alias,...' per line (e.g. object_alias.txt)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--predicate-aliases", o.predicate_alias_files,
                  "Predicate alias list in the same format (e.g. predicate_alias.txt)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--map", o.mapping_files,
                  "Your own name mapping ('category,alias,...' or 'alias<TAB>category'); wins over alias lists")
      ->check(CLI::ExistingFile);
  cmd->add_option("--vocab", o.vocabulary_file, "Keep only the categories listed in this file (one per line)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--extra-categories", o.extra_category_files,
                  "Names the robot will meet (its detector's labels, one per line, or a CSV's first column) that "
                  "become categories even where no relationship names them; repeatable")
      ->check(CLI::ExistingFile);
  cmd->add_option("--category-key", args.key, "Category key: name (normalised names) or synset (VG's first synset)")
      ->check(CLI::IsMember({"name", "synset"}))
      ->capture_default_str();
  cmd->add_flag("--no-singularize", args.no_singularize, "Keep plurals (default: WordNet plural to singular)");
  cmd->add_flag("--no-join-compounds", args.no_join,
                "Keep 'counter top' as two words (default: join when WordNet has the noun)");
  cmd->add_flag("--no-camel-split", args.no_camel, "Do not split CamelCase names such as CounterTop");
  cmd->add_flag("--merge-same-things", o.merge_same_things,
                "Merge categories that name the same thing through WordNet (fridge/refrigerator, countertop/counter); "
                "the first-named spelling stays");
  cmd->add_option("--synsets", o.synsets_file,
                  "VG's object_synsets.json: which WordNet sense each name stands for, for --merge-same-things")
      ->check(CLI::ExistingFile);
  cmd->add_option("--min-category-count", o.min_category_count, "Drop categories named fewer times than this")
      ->capture_default_str();
}

// What is counted and what becomes an edge, the split, and how the run behaves.
void add_graph_counting_options(CLI::App* cmd, GraphArgs& args) {
  auto& o = args.build;
  cmd->add_option("--predicates", o.predicates, "Predicates to count: spatial, all, or a file with one per line")
      ->capture_default_str();
  cmd->add_option("--min-count", o.min_count, "Edge when the count reaches this (4 = the paper's 'more than three')")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  cmd->add_option("--edge-rule", args.rule,
                  "any: some single predicate reaches --min-count; total: the sum over predicates does")
      ->check(CLI::IsMember({"any", "total"}))
      ->capture_default_str();
  cmd->add_option("--merge", args.merge, "Combining several sources per (pair, predicate): max or sum")
      ->check(CLI::IsMember({"max", "sum"}))
      ->capture_default_str();
  cmd->add_option("--split", args.split, "Link split fractions train/val/test")->capture_default_str();
  cmd->add_option("--seed", o.seed, "Seed of the link split")->capture_default_str();
  cmd->add_option("--threads", o.threads,
                  "Threads parsing images (0: one per core, at most 4); the output does not depend on it")
      ->capture_default_str();
  cmd->add_flag("--strict", o.strict, "Stop at the first bad record instead of skipping and counting it");
  cmd->add_option("--json-parser", o.json_parser,
                  "on-demand: read only the counted fields (fast); dom: build every image whole (the reference); "
                  "the output does not depend on it")
      ->transform(CLI::CheckedTransformer(
          std::map<std::string, dataset::VgReadOptions::JsonParser>{
              {"on-demand", dataset::VgReadOptions::JsonParser::kOnDemand},
              {"dom", dataset::VgReadOptions::JsonParser::kDom}},
          CLI::ignore_case))
      ->default_str("on-demand");
  cmd->add_flag("-q,--quiet", args.quiet, "No progress bar and no summary lines");
}

CLI::App* add_graph_inspect_subcommand(CLI::App* cmd) {
  auto inspect_args = std::make_shared<InspectArgs>();
  auto* inspect = cmd->add_subcommand("inspect", "Print a graph's summary, or a category's neighbours");
  inspect->add_option("file", inspect_args->file, "graph.gnng, or the directory gnnav graph wrote")->required();
  inspect->add_option("--category,-c", inspect_args->category, "Show this category's neighbours and their counts");
  inspect->add_option("--top", inspect_args->top, "How many rows to show")->capture_default_str();
  inspect->add_flag("--json", inspect_args->json, "Print JSON instead of a table");
  inspect->add_flag("--edges", inspect_args->edges, "Print every edge as TSV: a, b, predicate, count");
  inspect->callback([inspect_args] {
    InspectArgs a = *inspect_args;
    a.file = dataset::resolve_graph_path(a.file).string();
    run_inspect(a);
  });
  return inspect;
}

}  // namespace

void add_graph_command(CLI::App& app) {
  auto args = std::make_shared<GraphArgs>();
  auto* cmd = app.add_subcommand("graph", std::string(summary_of("graph")));
  cmd->footer(
      "With no --vg or --counts, the embedded default: the household sample and the VG150 spatial counts.\n"
      "Writes DIR/graph.gnng (binary, see docs/dataset.md), DIR/summary.json, DIR/categories.tsv\n"
      "(which raw names merged into which category) and DIR/predicates.tsv.\n"
      "Full VG: download relationships.json.zip from the Visual Genome site and pass it to --vg as is.");
  add_graph_input_options(cmd, *args);
  add_graph_name_options(cmd, *args);
  add_graph_counting_options(cmd, *args);
  auto* inspect = add_graph_inspect_subcommand(cmd);
  auto* exporter = add_graph_export_subcommand(*cmd);
  cmd->callback([args, inspect, exporter] {
    if (inspect->parsed() || exporter->parsed()) return;
    run_build(*args);
  });
}

}  // namespace gnnav::cli
