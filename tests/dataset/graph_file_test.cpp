#include "gnnav/dataset/graph_file.h"

#include <gtest/gtest.h>

#include "gnnav/common/error.h"
#include "gnnav/dataset/graph_builder.h"

namespace gnnav::dataset {
namespace {

CooccurrenceGraph sample_graph() {
  GraphBuildOptions o;
  o.progress = false;
  o.use_embedded_sample = true;
  return build_cooccurrence_graph(o).graph;
}

std::string error_of(const std::string& bytes) {
  try {
    deserialize_graph(bytes, "g.gnng");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(GraphFile, RoundTripsEveryField) {
  const CooccurrenceGraph g = sample_graph();
  const std::string bytes = serialize_graph(g);
  const CooccurrenceGraph h = deserialize_graph(bytes, "g.gnng");
  EXPECT_EQ(h.categories, g.categories);
  EXPECT_EQ(h.category_frequency, g.category_frequency);
  EXPECT_EQ(h.predicates, g.predicates);
  EXPECT_EQ(h.predicate_spatial, g.predicate_spatial);
  EXPECT_EQ(h.edges, g.edges);
  EXPECT_EQ(h.edge_count_begin, g.edge_count_begin);
  EXPECT_EQ(h.edge_count_predicate, g.edge_count_predicate);
  EXPECT_EQ(h.edge_count_value, g.edge_count_value);
  EXPECT_EQ(h.edge_count_forward, g.edge_count_forward);
  EXPECT_EQ(h.row_begin, g.row_begin);
  EXPECT_EQ(h.col, g.col);
  EXPECT_EQ(h.split.train_edges, g.split.train_edges);
  EXPECT_EQ(h.split.val_negatives, g.split.val_negatives);
  EXPECT_EQ(h.split.test_negatives, g.split.test_negatives);
  EXPECT_EQ(h.split.seed, g.split.seed);
  EXPECT_EQ(h.metadata_json, g.metadata_json);
  EXPECT_EQ(serialize_graph(h), bytes);
}

TEST(GraphFile, RefusesCorruptFiles) {
  const std::string good = serialize_graph(sample_graph());
  EXPECT_NE(error_of(good.substr(0, 10)).find("too short"), std::string::npos);
  EXPECT_NE(error_of(good.substr(0, good.size() - 8)).find("byte 16"), std::string::npos);
  std::string magic = good;
  magic[0] = 'X';
  EXPECT_NE(error_of(magic).find("not a gnnav graph"), std::string::npos);
  std::string version = good;
  version[8] = 9;
  EXPECT_NE(error_of(version).find("version 9"), std::string::npos);
  // Any flipped payload byte is caught by the checksum.
  for (size_t at : {size_t{64}, size_t{200}, good.size() / 2, good.size() - 1}) {
    std::string flipped = good;
    flipped[at] = static_cast<char>(flipped[at] ^ 0x40);
    EXPECT_NE(error_of(flipped).find("checksum"), std::string::npos) << "byte " << at;
  }
}

}  // namespace
}  // namespace gnnav::dataset
