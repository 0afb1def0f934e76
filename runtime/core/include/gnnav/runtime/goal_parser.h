#pragma once
// Instructions to goals on the robot: "Cut me some bread, please." -> cut bread knife. Runs the
// goal parser trained by `gnnav goal train` (models/goal_model.h), read through mmap and
// validated; parameters are bound once, so a parse is tokenising plus a forward pass over a
// dozen words (microseconds).
//
// Each word takes its vector from the model's token table, else from the optional word vectors
// (GloVe), else from the table word one typing error away ("knfe" -> knife), else zero. The
// model gives the task and the words that name the object and the subject;
// models::GoalVocabulary turns those into types, and a pointed word it cannot place maps onto
// the type nearest in GloVe (cosine to the mean vector of the type's words), so a noun the
// parser never saw still becomes a type the robot knows.
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "gnnav/models/goal_model.h"
#include "gnnav/models/word_vectors.h"

namespace gnnav::runtime {

struct Goal {
  std::string action, object, subject;  // lower-case single words; "unknown" when open
  std::string task;                     // clean, cook, cut, pick_and_place or delivery
  // The probability of each slot's answer: the task's, and the pointers' for the object and the
  // subject (a subject the task fixes, such as delivery's hand, has the task's).
  std::array<double, models::kGoalSlots> confidence{};
  // The word each pointer chose (an index into the instruction's tokens, models::tokenize), or
  // -1 when it chose none: which words the object and the subject came from.
  int object_word = -1, subject_word = -1;
  std::string sgl() const { return action + " " + object + " " + subject; }  // "cut bread knife"
};

class GoalParser {
 public:
  static GoalParser load(const std::filesystem::path& path, const models::WordVectors* extra = nullptr);
  static GoalParser from_bytes(std::string_view bytes, const std::string& name,
                               const models::WordVectors* extra = nullptr);
  Goal parse(std::string_view instruction);
  const models::GoalModelFile& model() const { return file_; }

 private:
  GoalParser(models::GoalModelFile file, const models::WordVectors* extra);
  const float* vector_of(const std::string& word) const;  // table, then the extra vectors; nullptr
  std::string nearest_type(const float* v) const;
  models::GoalModelFile file_;
  const models::WordVectors* extra_;
  std::map<std::string, int, std::less<>> index_;
  std::vector<std::pair<std::string, models::Matrix<float>>> type_vectors_;  // label, unit row
  models::GoalPredictor predictor_;                                          // every member of an ensemble, bound once
};

}  // namespace gnnav::runtime
