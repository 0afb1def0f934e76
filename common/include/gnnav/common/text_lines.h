#pragma once
// Line-by-line reading of a text held in memory, for the project's small text formats (alias
// lists, count tables, category lists): calls fn(line, line_number) for every line, numbered
// from 1, with the trailing '\n' and a Windows '\r' removed. One place, so every reader counts
// lines the same way in its error messages.
#include <cstddef>
#include <string_view>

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

}  // namespace gnnav
