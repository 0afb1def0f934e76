#pragma once
// Predicates: normalised like names (clean-up and aliases, no singularising: "on", "next to",
// "sitting on"), and classified as spatial or not. The paper's graph counts spatial
// relationships only: "knife on countertop" says where to look, "man wearing shirt" does not.
#include <set>
#include <span>
#include <string>
#include <string_view>

#include "gnnav/names/name_normalizer.h"

namespace gnnav::dataset {

// The documented default spatial list (see docs/dataset.md). Entries go through the same
// normalisation as the data, so with Xu et al.'s predicate aliases "next to" and "beside" land
// on their canonical "near", and so on.
std::span<const std::string_view> default_spatial_predicates();

// Support: the subject rests on, lies in, hangs from or is fixed to the object, which holds it
// up or contains it ("cup on counter", "knife in drawer", "towel hanging on rack"). A subset of
// the spatial list, without "near", "under", "behind" and the like, which place but do not
// hold. The support prior (`vg-support`, docs/eval.md) counts these.
std::span<const std::string_view> default_support_predicates();

class PredicateNormalizer {
 public:
  explicit PredicateNormalizer(const names::AliasTable* aliases) : aliases_(aliases) {}
  std::string canonical(std::string_view raw) const;

 private:
  const names::AliasTable* aliases_;
};

// Which predicates are counted (--predicates spatial|all|FILE).
class PredicateSelection {
 public:
  enum class Mode { kSpatial, kAll, kFile };
  // FILE: one predicate per line, '#' comments; throws gnnav::Error naming the file.
  static PredicateSelection parse(const std::string& spec, const PredicateNormalizer& normalizer);
  bool counts(const std::string& canonical) const;
  bool is_spatial(const std::string& canonical) const { return spatial_.count(canonical) > 0; }
  Mode mode() const { return mode_; }
  std::string describe() const;

 private:
  Mode mode_ = Mode::kSpatial;
  std::string file_;
  std::set<std::string> spatial_, chosen_;
};

}  // namespace gnnav::dataset
