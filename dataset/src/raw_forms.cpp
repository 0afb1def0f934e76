#include "raw_forms.h"

#include <algorithm>

namespace gnnav::dataset {

void RawForms::index(uint32_t ids) {
  begin_.assign(static_cast<size_t>(ids) + 1, 0);
  for (uint32_t id : ids_)
    if (id < ids) ++begin_[id + 1];
  for (size_t i = 1; i < begin_.size(); ++i) begin_[i] += begin_[i - 1];
  order_.resize(begin_.back());
  std::vector<uint32_t> next(begin_.begin(), begin_.end() - 1);
  for (uint32_t r = 0; r < ids_.size(); ++r)
    if (ids_[r] < ids) order_[next[ids_[r]]++] = r;
}

void RawForms::append_listed(uint32_t id, std::vector<RawCount>& out) const {
  if (id + 1 >= begin_.size()) return;
  for (uint32_t k = begin_[id]; k < begin_[id + 1]; ++k)
    out.push_back({strings_.str(order_[k]), strings_.count(order_[k])});
}

void RawNameReport::add(uint32_t id, std::string_view raw, uint64_t occurrences) {
  const uint32_t r = synset_raws_.intern(raw, 0);
  pairs_[uint64_t{id} << 32 | r] += occurrences;
}

void RawNameReport::merge(uint32_t from, uint32_t to, uint32_t categories) {
  if (merged_in_.size() < categories) merged_in_.resize(categories), moved_out_.resize(categories, 0);
  std::vector<uint32_t> moved;
  origins(from, moved);
  auto& into = merged_in_[to];
  into.insert(into.end(), moved.begin(), moved.end());
  merged_in_[from].clear();
  moved_out_[from] = 1;
}

void RawNameReport::index() {
  sorted_pairs_.assign(pairs_.begin(), pairs_.end());
  std::sort(sorted_pairs_.begin(), sorted_pairs_.end());
}

void RawNameReport::origins(uint32_t id, std::vector<uint32_t>& out) const {
  out.clear();
  const bool merged = id < merged_in_.size();
  if (!merged || !moved_out_[id]) out.push_back(id);
  if (merged) out.insert(out.end(), merged_in_[id].begin(), merged_in_[id].end());
}

void RawNameReport::list(const RawForms& names, uint32_t id, std::vector<RawCount>& out) const {
  out.clear();
  std::vector<uint32_t> from;
  origins(id, from);
  for (uint32_t c : from) {
    names.append_listed(c, out);
    auto it = std::lower_bound(sorted_pairs_.begin(), sorted_pairs_.end(),
                               std::pair<uint64_t, uint64_t>{uint64_t{c} << 32, 0});
    for (; it != sorted_pairs_.end() && (it->first >> 32) == c; ++it)
      out.push_back({synset_raws_.str(static_cast<uint32_t>(it->first)), it->second});
  }
  if (from.size() > 1 || !sorted_pairs_.empty()) {  // equal strings from several places: summed
    std::sort(out.begin(), out.end(), [](const RawCount& a, const RawCount& b) { return a.raw < b.raw; });
    size_t n = 0;
    for (size_t i = 0; i < out.size(); ++i) {
      if (n > 0 && out[n - 1].raw == out[i].raw)
        out[n - 1].count += out[i].count;
      else
        out[n++] = out[i];
    }
    out.resize(n);
  }
  sort_for_report(out);
}

void sort_for_report(std::vector<RawCount>& v) {
  std::sort(v.begin(), v.end(), [](const RawCount& a, const RawCount& b) {
    return a.count != b.count ? a.count > b.count : a.raw < b.raw;
  });
}

}  // namespace gnnav::dataset
