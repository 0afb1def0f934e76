#pragma once
// Instructions to goals on the robot: "Cut the bread with the knife." -> cut bread knife. Runs
// the goal parser trained by `gnnav goal train` (models/goal_model.h), read through mmap and
// validated; parameters are bound once, so a parse is tokenising plus a forward pass over a
// dozen words (microseconds). Words the model's token table lacks take their vector from
// optional word vectors (GloVe), so synonyms the templates never used still mean something.
#include <array>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>

#include "gnnav/models/goal_model.h"
#include "gnnav/models/word_vectors.h"

namespace gnnav::runtime {

struct Goal {
  std::string action, object, subject;          // lower-case single words; "unknown" when open
  std::array<double, models::kGoalSlots> confidence{};  // softmax probability of each slot's answer
  std::string sgl() const { return action + " " + object + " " + subject; }  // "cut bread knife"
};

class GoalParser {
 public:
  static GoalParser load(const std::filesystem::path& path, const models::WordVectors* extra = nullptr);
  static GoalParser from_bytes(std::string_view bytes, const std::string& name, const models::WordVectors* extra = nullptr);
  Goal parse(std::string_view instruction);
  const models::GoalModelFile& model() const { return file_; }

 private:
  GoalParser(models::GoalModelFile file, const models::WordVectors* extra);
  models::GoalModelFile file_;
  const models::WordVectors* extra_;
  std::map<std::string, int, std::less<>> index_;
  models::PlainContext<float> ctx_;
  models::GoalParamVars<int> params_;
  size_t mark_ = 0;
};

}  // namespace gnnav::runtime
