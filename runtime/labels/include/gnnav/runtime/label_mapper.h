#pragma once
// Detector labels onto the model's vocabulary. A detector says "CounterTop", "ButterKnife",
// "tv" or "dining table"; the model knows the categories it was trained on. In order:
//   1. exact:      the label is a vocabulary name;
//   2. normalised: the dataset stage's normalisation (gnnav_names: clean-up, camelCase split,
//                  aliases, WordNet singular, compound joining) gives a vocabulary name;
//   3. nearest:    zero-shot, for a label the model never saw: the vocabulary category whose
//                  GloVe feature is closest (cosine) to the label's, if at least
//                  Options::min_similarity;
//   4. otherwise unmapped (category -1), and the object takes no part in predictions.
// Every result says which step produced it. A component of its own (gnnav::runtime_labels):
// the normalisation needs ICU and WordNet's files, and the runtime core links Eigen only.
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "gnnav/models/word_vectors.h"
#include "gnnav/names/name_normalizer.h"
#include "gnnav/runtime/runtime_model.h"

namespace gnnav::runtime {

struct LabelMapperOptions {
  std::vector<std::string> alias_files;  // "canonical,alias,..." lists, e.g. object_alias.txt
  // The built-in list for AI2-THOR 5.0 types the older THOR class list lacks (DiningTable ->
  // tabletop, SideTable -> night stand, ...; runtime/labels/data/ai2thor_type_aliases.txt),
  // loaded before alias_files.
  bool ai2thor_aliases = false;
  names::NameNormalizerOptions normalization;  // the dataset stage's defaults
  double min_similarity = 0.5;                 // cosine of GloVe features for the nearest-category fallback
};

struct LabelMapping {
  enum class How { kExact, kNormalized, kNearest, kUnmapped };
  std::string label;
  int32_t category = -1;
  std::string category_name;
  How how = How::kUnmapped;
  double similarity = 0;   // the cosine, for kNearest
  std::string normalized;  // what step 2 made of the label
};

const char* mapping_name(LabelMapping::How how);
std::string_view ai2thor_type_aliases();  // the built-in list's text

class LabelMapper {
 public:
  // `vectors` may be null: then step 3 is skipped. Throws gnnav::Error for unreadable alias files.
  LabelMapper(const RuntimeModel& model, const models::WordVectors* vectors, LabelMapperOptions options = {});
  LabelMapping map(std::string_view label) const;  // results are cached per label

 private:
  const RuntimeModel& model_;
  const models::WordVectors* vectors_;
  LabelMapperOptions options_;
  names::AliasTable aliases_;
  std::unique_ptr<names::NameNormalizer> normalizer_;
  models::Matrix<float> unit_features_;  // the vocabulary's GloVe features, unit rows
  mutable std::unordered_map<std::string, LabelMapping> cache_;
};

}  // namespace gnnav::runtime
