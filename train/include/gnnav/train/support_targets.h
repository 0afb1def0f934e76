#pragma once
// What the graded support head learns from (models/gat_model.h, score_support): for each subject
// category, the distribution of where Visual Genome puts it,
//   q(f | t) = S(t -> f) / sum_g S(t -> g),
//   S(t -> f) = count(t <support predicate> f) + any_weight * count(t (any) f) [fills in],
// from the graph's per-predicate counts with t as the subject (cooccurrence_graph.h
// edge_count_forward; both directions when the graph has none), over the given edges only (the
// training edges: test edges stay unseen). Support predicates are dataset::
// default_support_predicates ("on", "in", "hanging on", ...); "(any)" is what a pair table
// without predicates counts (vg_thor101_pair_counts.tsv), every relationship summed: it fills in
// only for a pair with a category that no count with a predicate names (AI2-THOR's towel holder,
// stove burner, sink basin), and is ignored where real support predicates speak for both
// categories (there it would add "window behind bread" as if it were "bread on window"). An
// object that no predicate names also inherits, at kind_weight, what rests on the named kind of
// thing it is: S(t -> desk) += kind_weight * S(t -> table) (WordNet: a desk is a kind of table).
// A subject is a list when S sums to at
// least min_total; each list is weighted by log(1 + its total), so a subject VG mentions a
// thousand times counts more than one it mentions four times, but not a thousand times more.
//
// Recipe::kHolderAffinity separates what the measurements set apart: how much a piece of
// furniture holds anything (the target-blind part, which VG's support predicates count well)
// from what goes with this target more than with anything (a PMI-like ratio, where VG's photo
// bias, "food on table", is the strongest):
//   q(f | t) ∝ (H(f) + 1)^holder_power · ((A(t, f) + 1/2) / (A(f) + 1)^affinity_norm)^affinity_weight
//   H(f) = sum_t S(t -> f) over the support predicates (t the subject, f the object); for an
//          object no predicate names, max(kind_weight · H(its named kind), holder_fill · ρ ·
//          A_in(f)), A_in(f) the predicate-less relationships with f as the object and ρ the
//          ratio of H to A_in over the categories that have both (the two tables' scales);
//   A(t, f) the predicate-less relationships between t and f (both directions), A(f) their sum
//          over f's pairs; a subject the pair table never names takes its support counts
//          (both directions) instead.
// and a holder whose name says it holds t (names::NamedHolder: a towel holder for a towel) weighs
// at least named_weight times the best other candidate (√named_weight when it names only t's
// kind: a towel holder for a hand towel). VG photographs such holders too rarely for their counts to say what they hold
// (its "hand towel holder" has no relationship at all); their names say it. holder_power < 1 tempers the target-blind
// part: VG's support counts are of photographs, where a table (restaurants, picnics, desks called tables) holds six
// times what a counter does, far more than a home's tables hold. Every subject with at least min_total of either
// evidence is a list. The recipe's numbers were chosen on floorplans 1-20 (docs/train.md).
#include <cstdint>
#include <vector>

#include "gnnav/dataset/cooccurrence_graph.h"
#include "gnnav/models/ops.h"

namespace gnnav::train {

struct SupportTargetOptions {
  enum class Recipe { kCounts, kHolderAffinity };
  Recipe recipe = Recipe::kCounts;  // kCounts: q proportional to S (above)
  double affinity_weight = 0.5;     // kHolderAffinity's exponents and fill (chosen on floorplans 1-20)
  double affinity_norm = 0.75;
  double holder_fill = 1.0;
  double holder_power = 1.0;  // 1: H as counted; the default model's recipe tempers it (docs/train.md)
  double named_weight = 0.0;  // a holder named for the target: this times the best other's weight (0: names not used)
  // An object no predicate names gets, at this weight, what VG puts on the kind of thing it is
  // (names::VocabularyMatcher's kind-of and head steps onto a named category: desk -> table).
  double kind_weight = 0.0;  // 0: measured best overall on floorplans 1-20 (docs/train.md)
  double any_weight = 0.0;  // a predicate-less relationship that fills in, against a support predicate's 1 (0: measured
                            // best, docs/train.md)
  double min_total = 4;     // the paper's "more than three times", for a list
  // Candidates of each list: every other category when the graph has at most this many;
  // otherwise the positives and `negatives` categories drawn at random (seeded).
  uint32_t all_candidates_up_to = 1024;
  uint32_t negatives = 256;
  uint64_t seed = 0;
};

// One row per (list, candidate): target and candidate category ids; the lists' boundaries,
// target distribution and weights for models::listwise_cross_entropy_forward.
struct SupportLists {
  std::vector<int32_t> targets, candidates;
  models::ListwiseTargets lists;
  std::vector<int32_t> subjects;  // the subject of each list
  size_t rows() const { return targets.size(); }
};

// Whether a graph predicate (canonical name) is a support predicate.
bool is_support_predicate(const std::string& name);

SupportLists support_lists(const dataset::CooccurrenceGraph& graph, const std::vector<uint32_t>& edge_ids,
                           const SupportTargetOptions& options);

}  // namespace gnnav::train
