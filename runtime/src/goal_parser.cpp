#include "gnnav/runtime/goal_parser.h"

#include <cmath>

#include "gnnav/common/error.h"
#include "gnnav/runtime/mapped_file.h"

namespace gnnav::runtime {

GoalParser GoalParser::load(const std::filesystem::path& path, const models::WordVectors* extra) {
  const MappedFile f(path);
  return GoalParser(models::parse_goal_model(f.bytes(), path.string()), extra);
}

GoalParser GoalParser::from_bytes(std::string_view bytes, const std::string& name, const models::WordVectors* extra) {
  return GoalParser(models::parse_goal_model(bytes, name), extra);
}

GoalParser::GoalParser(models::GoalModelFile file, const models::WordVectors* extra) : file_(std::move(file)), extra_(extra) {
  if (extra_ && extra_->dim() != file_.params.config.token_dim)
    throw Error("goal parser: the word vectors have " + std::to_string(extra_->dim()) + " dimensions, the model " +
                std::to_string(file_.params.config.token_dim));
  for (size_t i = 0; i < file_.tokens.size(); ++i) index_.emplace(file_.tokens[i], static_cast<int>(i));
  params_ = models::bind_goal_parameters(ctx_, file_.params);
  mark_ = ctx_.mark();
}

Goal GoalParser::parse(std::string_view instruction) {
  const auto tokens = models::tokenize(instruction);
  const int dim = file_.params.config.token_dim;
  models::Matrix<float> x = models::Matrix<float>::Zero(static_cast<Eigen::Index>(tokens.size()), dim);
  for (size_t i = 0; i < tokens.size(); ++i) {
    if (auto it = index_.find(tokens[i]); it != index_.end()) {
      x.row(static_cast<Eigen::Index>(i)) = file_.token_vectors.row(it->second);
    } else if (extra_) {
      if (const float* v = extra_->find(tokens[i])) x.row(static_cast<Eigen::Index>(i)) = models::ConstMatrixMap<float>(v, 1, dim);
    }
  }
  const auto batch = models::GoalBatch::from_sentences({x}, dim);
  ctx_.rewind(mark_);
  const auto logits = models::goal_logits(ctx_, params_, ctx_.constant(batch.x), batch);
  Goal g;
  std::array<std::string*, models::kGoalSlots> out = {&g.action, &g.object, &g.subject};
  for (size_t k = 0; k < models::kGoalSlots; ++k) {
    const auto row = ctx_.value(logits[k]).row(0);
    Eigen::Index best = 0;
    const float mx = row.maxCoeff(&best);
    const double sum = (row.array() - mx).exp().sum();
    *out[k] = file_.params.config.classes[k][static_cast<size_t>(best)];
    g.confidence[k] = 1.0 / sum;
  }
  return g;
}

}  // namespace gnnav::runtime
