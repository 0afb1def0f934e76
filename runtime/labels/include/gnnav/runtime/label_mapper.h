#pragma once
// Detector labels onto the model's vocabulary. A detector says "CounterTop", "ButterKnife",
// "tv" or "dining table"; the model knows the categories it was trained on. In order:
//   1. exact:      the label is a vocabulary name;
//   2. normalised: the dataset stage's normalisation (gnnav_names: clean-up, camelCase split,
//                  aliases, WordNet singular, compound joining) gives a vocabulary name;
//   3. wordnet:    an open vocabulary, for a noun the model never saw: WordNet's synonym,
//                  surface or kind of (names::VocabularyMatcher::match: a desk is a kind of
//                  table), over the model's vocabulary;
//   4. head:       a phrase WordNet does not know ("toy truck", "blue ceramic mug") by its head
//                  noun, the last word, through steps 1-3;
//   5. nearest:    the vocabulary category whose GloVe feature is closest (cosine) to the
//                  label's, if at least Options::min_similarity;
//   6. wordnet:    the nearest relative in WordNet (VocabularyMatcher::relatives: a stapler and a
//                  laptop are both machines), of the label or else of its head noun; after the
//                  vectors, because a cousin is a weaker stand-in than a kind (a faucet's
//                  relative "device" says less than its vector's "bathtub");
//   7. nearest:    the vectors once more, down to Options::last_similarity;
//   8. otherwise unmapped (category -1), and the object takes no part in predictions; callers
//                  that were asked for it (a target) say so as an error.
// Every result says which step produced it. A component of its own (gnnav::runtime_labels):
// the normalisation needs ICU and WordNet's files, and the runtime core links Eigen only.
#include <memory>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "gnnav/models/word_vectors.h"
#include "gnnav/names/name_normalizer.h"
#include "gnnav/names/vocabulary_match.h"
#include "gnnav/runtime/runtime_model.h"

namespace gnnav::runtime {

struct LabelMapperOptions {
  std::vector<std::string> alias_files;  // "canonical,alias,..." lists, e.g. object_alias.txt
  // The built-in list for AI2-THOR 5.0 types the older THOR class list lacks (DiningTable ->
  // tabletop, SideTable -> night stand, ...; runtime/labels/data/ai2thor_type_aliases.txt),
  // loaded before alias_files.
  bool ai2thor_aliases = false;
  names::NameNormalizerOptions normalization;  // the dataset stage's defaults
  double min_similarity = 0.5;                 // cosine of GloVe features for step 5
  double last_similarity = 0.4;                // and for step 7, the last resort
  bool wordnet = true;                         // steps 3-4's WordNet walk (false: exact, normalised and nearest only)
  names::VocabularyMatcher::Options matching;  // step 3's limits (vocabulary_match.h)
  // Step 3's relatives, with word vectors: the relative with the largest cosine of GloVe features
  // minus this per WordNet step, so that of a stapler's relatives (machines, devices) the one
  // that also shares its contexts wins; without vectors, the fewest steps.
  double relative_step_cost = 0.1;
};

struct LabelMapping {
  enum class How { kExact, kNormalized, kWordNet, kHead, kNearest, kUnmapped };
  std::string label;
  int32_t category = -1;
  std::string category_name;
  How how = How::kUnmapped;
  double similarity = 0;   // the cosine, for kNearest
  std::string normalized;  // what step 2 made of the label
  // Steps 3-4: which WordNet rule, and through what ("kind of, 1 step", "relative via machine,
  // 3 steps"; for a head: "head \"truck\": exact").
  std::string rule;
};

const char* mapping_name(LabelMapping::How how);
std::string_view ai2thor_type_aliases();  // the built-in list's text

class LabelMapper {
 public:
  // `vectors` may be null: then step 3 is skipped. Throws gnnav::Error for unreadable alias files.
  LabelMapper(const RuntimeModel& model, const models::WordVectors* vectors, LabelMapperOptions options = {});
  // Steps 1-5 and 8: what a detector's label or a map's furniture maps by. Cached per label.
  LabelMapping map(std::string_view label) const;
  // Every step, 6-7 too: for the object the robot is asked to find ("stapler"), where a weak
  // stand-in beats none. Not for detections: a faucet taken for a lamp-like "device" would
  // be a false sighting of whatever else maps there.
  LabelMapping map_target(std::string_view label) const;

 private:
  // Steps 1-3 (4-5 too for the whole phrase; 6-7 too when `open`).
  LabelMapping map_words(std::string_view label, bool whole_phrase, bool open) const;
  bool map_wordnet(LabelMapping& m, bool relatives) const;  // step 3, or 6 (relatives)
  bool map_head(LabelMapping& m, bool relatives) const;     // step 4, or 6's head
  names::VocabularyMatch best_relative(const std::string& normalized) const;
  bool label_vector(const std::string& normalized, Eigen::VectorXf& v) const;  // unit; false: no known word
  bool map_nearest(LabelMapping& m, double min_similarity) const;              // steps 5 and 7
  const RuntimeModel& model_;
  const models::WordVectors* vectors_;
  LabelMapperOptions options_;
  names::AliasTable aliases_;
  std::unique_ptr<names::NameNormalizer> normalizer_;
  std::unique_ptr<names::VocabularyMatcher> matcher_;  // over the model's vocabulary; null without options.wordnet
  models::Matrix<float> unit_features_;                // the vocabulary's GloVe features, unit rows
  // map() and map_target() through their own cache (`open`: WordNet's relatives too).
  LabelMapping cached(std::string_view label, bool open) const;
  mutable std::unordered_map<std::string, LabelMapping> cache_, target_cache_;
};

}  // namespace gnnav::runtime
