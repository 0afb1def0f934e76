#include "gnnav/dataset/count_table_reader.h"

#include <simdjson.h>

#include <algorithm>
#include <cctype>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/text_lines.h"

namespace gnnav::dataset {

namespace {

std::string lower(std::string_view s) {
  std::string r(s);
  std::transform(r.begin(), r.end(), r.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return r;
}

}  // namespace

CountTable parse_count_table(std::string_view text, const std::string& name) {
  CountTable t;
  size_t line_no = 0;
  size_t columns = 0;
  auto fail = [&](size_t column, const std::string& what) {
    throw Error(name + ": line " + std::to_string(line_no) + (column > 0 ? ", column " + std::to_string(column) : "") +
                ": " + what);
  };
  for_each_line(text, [&](std::string_view line, size_t n) {
    line_no = n;
    if (!simdjson::validate_utf8(line.data(), line.size())) fail(0, "invalid UTF-8");
    if (line.find_first_not_of(" \t") == std::string_view::npos) return;
    auto cols = split(line, '\t');
    if (columns == 0) {
      if (cols.size() != 3 && cols.size() != 4)
        fail(0, "expected a tab-separated header 'subject, predicate, object, count' or 'a, b, count', found " +
                    std::to_string(cols.size()) + " column(s)" +
                    (line.find(',') != std::string_view::npos ? " (commas are not separators here)" : ""));
      if (lower(cols.back()) != "count") fail(cols.size(), "the last header column must be 'count'");
      columns = cols.size();
      t.has_predicate = columns == 4;
      for (auto c : cols) t.header.emplace_back(c);
      return;
    }
    if (cols.size() != columns)
      fail(0, "expected " + std::to_string(columns) + " tab-separated columns like the header, found " +
                  std::to_string(cols.size()));
    std::string_view count = cols.back();
    uint64_t value = 0;
    if (count.empty() || count.size() > 19 ||
        !std::all_of(count.begin(), count.end(), [](char c) { return c >= '0' && c <= '9'; }))
      fail(columns, "expected a non-negative integer count, found '" + std::string(count) + "'");
    for (char c : count) value = value * 10 + static_cast<uint64_t>(c - '0');
    for (size_t c = 0; c + 1 < columns; ++c)
      if (cols[c].find_first_not_of(' ') == std::string_view::npos) fail(c + 1, "empty name");
    CountRow row{};
    row.subject = t.names.intern(cols[0]);
    if (t.has_predicate) {
      row.predicate = t.predicates.intern(cols[1]);
      row.object = t.names.intern(cols[2]);
    } else {
      row.predicate = CountTable::kNoPredicate;
      row.object = t.names.intern(cols[1]);
    }
    row.count = value;
    t.total_count += value;
    t.rows.push_back(row);
  });
  if (columns == 0) throw Error(name + ": line 1: empty file, expected a header line");
  if (t.rows.empty()) throw Error(name + ": line " + std::to_string(line_no) + ": no rows after the header");
  return t;
}

CountTable read_count_table(const std::string& path) { return parse_count_table(read_whole_file(path), path); }

}  // namespace gnnav::dataset
