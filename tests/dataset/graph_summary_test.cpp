// The graph summary's schema (dataset/graph_summary.h): what the writer puts into summary.json
// the readers get back, and a summary that lacks a key fails its reader with the file and the
// key named.
#include "gnnav/dataset/graph_summary.h"

#include <gtest/gtest.h>

#include <string>

#include "gnnav/common/error.h"

namespace gnnav::dataset {
namespace {

// A build of the embedded default (household sample and VG150 counts): every section filled.
GraphSummary embedded_default_summary() {
  GraphBuildOptions o;
  o.progress = false;
  return summarise_graph_build(build_cooccurrence_graph(o), o, 12345);
}

std::string summary_error_of(const std::string& text, const std::string& file) {
  try {
    GraphSummary::from_json(text, file);
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

// `text` with the key `key` (quoted, first occurrence) renamed so that the reader misses it.
std::string summary_without_key(std::string text, const std::string& key) {
  const std::string quoted = "\"" + key + "\"";
  const size_t at = text.find(quoted);
  EXPECT_NE(at, std::string::npos) << key;
  if (at != std::string::npos) text.replace(at, quoted.size(), "\"renamed_" + key + "\"");
  return text;
}

TEST(GraphSummary, WhatTheWriterPutsInTheReaderGetsBack) {
  const GraphSummary s = embedded_default_summary();
  ASSERT_GT(s.categories, 0u);
  ASSERT_EQ(s.sources.size(), 2u);
  const std::string text = s.to_json();
  const GraphSummary r = GraphSummary::from_json(text, "g/summary.json");
  EXPECT_EQ(r.images, s.images);
  EXPECT_EQ(r.relationships, s.relationships);
  EXPECT_EQ(r.skipped.by_reason, s.skipped.by_reason);
  EXPECT_EQ(r.categories, s.categories);
  EXPECT_EQ(r.edges, s.edges);
  EXPECT_DOUBLE_EQ(r.density, s.density);
  ASSERT_EQ(r.degree.top.size(), s.degree.top.size());
  EXPECT_EQ(r.degree.top[0].category, s.degree.top[0].category);
  EXPECT_EQ(r.predicates.selection, "spatial");
  EXPECT_EQ(r.edge_rule.rule, "any");
  EXPECT_EQ(r.split.test_edges, s.split.test_edges);
  EXPECT_EQ(r.sources[1].kind, "embedded");
  EXPECT_EQ(r.peak_rss_bytes, 12345u);
  EXPECT_EQ(r.to_json(), text);  // nothing lost on the way
}

TEST(GraphSummary, AMissingKeyNamesTheFileAndTheKey) {
  const std::string text = embedded_default_summary().to_json();
  for (const std::string key : {"edges", "isolated", "test_edges", "selection", "empty_name"}) {
    const std::string e = summary_error_of(summary_without_key(text, key), "g/summary.json");
    EXPECT_NE(e.find("g/summary.json"), std::string::npos) << e;
    EXPECT_NE(e.find("missing key \"" + key + "\""), std::string::npos) << e;
  }
}

TEST(GraphSummary, AKeyOfTheWrongTypeNamesTheFileAndTheKey) {
  std::string text = embedded_default_summary().to_json();
  const size_t at = text.find("\"selection\": \"spatial\"");
  ASSERT_NE(at, std::string::npos) << text;
  text.replace(at, 22, "\"selection\": 7");
  const std::string e = summary_error_of(text, "g/summary.json");
  EXPECT_NE(e.find("g/summary.json"), std::string::npos) << e;
  EXPECT_NE(e.find("\"selection\" is not a string"), std::string::npos) << e;
}

}  // namespace
}  // namespace gnnav::dataset
