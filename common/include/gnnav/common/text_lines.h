#pragma once
// Line-by-line reading of a text held in memory, for the project's small text formats (alias
// lists, count tables, category lists): calls fn(line, line_number) for every line, numbered
// from 1, with the trailing '\n' and a Windows '\r' removed. One place, so every reader counts
// lines the same way in its error messages. split() cuts a line into its fields.
#include <cstddef>
#include <string_view>
#include <vector>

namespace gnnav {

template <class F>
void for_each_line(std::string_view text, F&& fn) {
  size_t pos = 0, line_no = 0;
  while (pos < text.size()) {
    size_t eol = text.find('\n', pos);
    if (eol == std::string_view::npos) eol = text.size();
    std::string_view line = text.substr(pos, eol - pos);
    pos = eol + 1;
    if (!line.empty() && line.back() == '\r') line.remove_suffix(1);
    fn(line, ++line_no);
  }
}

// The fields of `line` between the separators: "a,,b" -> {"a", "", "b"}; "" -> {""}.
inline std::vector<std::string_view> split(std::string_view line, char sep) {
  std::vector<std::string_view> out;
  size_t b = 0;
  while (true) {
    const size_t c = line.find(sep, b);
    out.push_back(line.substr(b, c == std::string_view::npos ? std::string_view::npos : c - b));
    if (c == std::string_view::npos) return out;
    b = c + 1;
  }
}

}  // namespace gnnav
