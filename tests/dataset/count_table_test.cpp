#include "gnnav/dataset/count_table_reader.h"

#include <gtest/gtest.h>

#include "gnnav/common/error.h"
#include "test_data.h"

namespace gnnav::dataset {
namespace {

std::string table_error_of(const std::string& text) {
  try {
    parse_count_table(text, "t.tsv");
  } catch (const Error& e) {
    return e.what();
  }
  return "";
}

TEST(CountTable, ReadsBothLayouts) {
  auto t = parse_count_table(
      "subject\tpredicate\tobject\tcount\ncloud\tin\tsky\t20018\n\nwindow\ton\tbuilding\t15919\r\n", "t.tsv");
  EXPECT_TRUE(t.has_predicate);
  ASSERT_EQ(t.rows.size(), 2u);
  EXPECT_EQ(t.names.str(t.rows[1].object), "building");
  EXPECT_EQ(t.total_count, 20018u + 15919u);
  auto p = parse_count_table("row_class\tcol_class\tcount\nAlarmClock\tBed\t10\n", "p.tsv");
  EXPECT_FALSE(p.has_predicate);
  EXPECT_EQ(p.rows[0].predicate, CountTable::kNoPredicate);
}

TEST(CountTable, ErrorsNameTheLineAndColumn) {
  EXPECT_NE(table_error_of("").find("line 1: empty file"), std::string::npos);
  EXPECT_NE(table_error_of("a,b,count\nx,y,1\n").find("commas"), std::string::npos);
  EXPECT_NE(table_error_of("a\tb\tn\n").find("'count'"), std::string::npos);
  EXPECT_NE(table_error_of("a\tb\tcount\nx\ty\t-3\n").find("line 2, column 3"), std::string::npos);
  EXPECT_NE(table_error_of("a\tb\tcount\nx\ty\n").find("line 2: expected 3"), std::string::npos);
  EXPECT_NE(table_error_of("a\tb\tcount\nx\t \t4\n").find("line 2, column 2: empty name"), std::string::npos);
  EXPECT_NE(table_error_of("a\tb\tcount\nx\ty\t4\n\xff\tb\t1\n").find("line 3: invalid UTF-8"), std::string::npos);
  EXPECT_NE(table_error_of("a\tb\tcount\n").find("no rows"), std::string::npos);
}

TEST(CountTable, ReadsTheRealTables) {
  GNNAV_REQUIRE_SHARED("vg/vg150_train_triplet_counts.tsv");
  auto t = read_count_table((testing::shared_data() / "vg/vg150_train_triplet_counts.tsv").string());
  EXPECT_EQ(t.rows.size(), 47501u);
  EXPECT_EQ(t.total_count, 821166u);
  auto p = read_count_table((testing::shared_data() / "vg/vg_thor101_pair_counts.tsv").string());
  EXPECT_FALSE(p.has_predicate);
}

}  // namespace
}  // namespace gnnav::dataset
