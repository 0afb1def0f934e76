#include "gnnav/scoring/metrics.h"

#include <algorithm>
#include <numeric>

namespace gnnav::scoring {

double roc_auc(const std::vector<double>& s, const std::vector<float>& y) {
  std::vector<size_t> order(s.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return s[a] < s[b]; });
  double rank_sum = 0, pos = 0;
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && s[order[j + 1]] == s[order[i]]) ++j;
    const double rank = (static_cast<double>(i) + static_cast<double>(j)) / 2.0 + 1.0;
    for (size_t k = i; k <= j; ++k)
      if (y[order[k]] > 0.5f) {
        rank_sum += rank;
        pos += 1;
      }
    i = j + 1;
  }
  const double neg = static_cast<double>(s.size()) - pos;
  if (pos == 0 || neg == 0) return 0.5;
  return (rank_sum - pos * (pos + 1) / 2.0) / (pos * neg);
}

double average_precision(const std::vector<double>& s, const std::vector<float>& y) {
  std::vector<size_t> order(s.size());
  std::iota(order.begin(), order.end(), 0);
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) { return s[a] > s[b]; });
  double total_pos = 0;
  for (float v : y) total_pos += v > 0.5f ? 1 : 0;
  if (total_pos == 0) return 0;
  double tp = 0, seen = 0, ap = 0, prev_recall = 0;
  for (size_t i = 0; i < order.size();) {
    size_t j = i;
    while (j + 1 < order.size() && s[order[j + 1]] == s[order[i]]) ++j;
    for (size_t k = i; k <= j; ++k) {
      tp += y[order[k]] > 0.5f ? 1 : 0;
      seen += 1;
    }
    const double recall = tp / total_pos;
    ap += (recall - prev_recall) * (tp / seen);
    prev_recall = recall;
    i = j + 1;
  }
  return ap;
}

double accuracy_at_half(const std::vector<double>& p, const std::vector<float>& y) {
  if (p.empty()) return 0;
  double ok = 0;
  for (size_t i = 0; i < p.size(); ++i) ok += ((p[i] >= 0.5) == (y[i] > 0.5f)) ? 1 : 0;
  return ok / static_cast<double>(p.size());
}

}  // namespace gnnav::scoring
