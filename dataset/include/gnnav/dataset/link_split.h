#pragma once
#include "gnnav/dataset/cooccurrence_graph.h"

namespace gnnav::dataset {

// Splits the graph's edges as PyTorch Geometric's RandomLinkSplit does (undirected,
// neg_sampling_ratio 1): a seeded permutation of the edge ids, the first floor(val*E) to
// validation, the next floor(test*E) to test, the rest to training; then one negative per val
// and test positive, uniform over non-edges without self loops, all distinct. Fractions must be
// in [0, 1] and add up to 1. Throws gnnav::Error if the graph is too dense to find negatives.
LinkSplit make_link_split(const CooccurrenceGraph& graph, double train, double val, double test, uint64_t seed);

// Parses "0.85/0.05/0.10" (throws gnnav::Error with what was expected).
std::array<double, 3> parse_split_fractions(const std::string& spec);

}  // namespace gnnav::dataset
