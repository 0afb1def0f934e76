#pragma once
// Binary classification metrics over scores and 0/1 labels.
#include <vector>

namespace gnnav::scoring {

// ROC-AUC as the Mann-Whitney U statistic: the probability that a random positive scores
// above a random negative, ties counted one half.
double roc_auc(const std::vector<double>& scores, const std::vector<float>& labels);
// Average precision as scikit-learn defines it: sum over thresholds of (R_k - R_{k-1}) P_k,
// tied scores forming one threshold.
double average_precision(const std::vector<double>& scores, const std::vector<float>& labels);
// Share of (probability >= 0.5) == label.
double accuracy_at_half(const std::vector<double>& probabilities, const std::vector<float>& labels);

}  // namespace gnnav::scoring
