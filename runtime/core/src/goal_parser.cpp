#include "gnnav/runtime/goal_parser.h"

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

GoalParser::GoalParser(models::GoalModelFile file, const models::WordVectors* extra)
    : file_(std::move(file)), extra_(extra), predictor_(file_) {
  const int dim = file_.params.config.token_dim;
  if (extra_ && extra_->dim() != dim)
    throw Error("goal parser: the word vectors have " + std::to_string(extra_->dim()) + " dimensions, the model " +
                std::to_string(dim));
  for (size_t i = 0; i < file_.tokens.size(); ++i) index_.emplace(file_.tokens[i], static_cast<int>(i));
  for (const auto& [label, words] : file_.vocabulary.types) {
    models::Matrix<float> mean = models::Matrix<float>::Zero(1, dim);
    for (const auto& w : models::tokenize(words))
      if (const float* v = vector_of(w)) mean += models::ConstMatrixMap<float>(v, 1, dim);
    if (mean.norm() > 0) type_vectors_.emplace_back(label, mean / mean.norm());
  }
}

const float* GoalParser::vector_of(const std::string& word) const {
  if (auto it = index_.find(word); it != index_.end())
    return &file_.token_vectors(it->second, 0);  // row-major: the row is contiguous
  return extra_ ? extra_->find(word) : nullptr;
}

std::string GoalParser::nearest_type(const float* v) const {
  const int dim = file_.params.config.token_dim;
  const models::ConstMatrixMap<float> x(v, 1, dim);
  if (x.norm() == 0) return "";
  std::string best;
  float best_cos = -2;
  for (const auto& [label, unit] : type_vectors_) {
    const float c = unit.cwiseProduct(x).sum() / x.norm();
    if (c > best_cos) best_cos = c, best = label;
  }
  return best;
}

Goal GoalParser::parse(std::string_view instruction) {
  std::vector<std::string> tokens = models::tokenize(instruction);
  const int dim = file_.params.config.token_dim;
  models::Matrix<float> x = models::Matrix<float>::Zero(static_cast<Eigen::Index>(tokens.size()), dim);
  for (size_t i = 0; i < tokens.size(); ++i) {
    // A word outside the token table one typing error from a word in it is that word: the
    // table holds what the parser learned on, and GloVe's vocabulary holds misspellings too.
    if (!index_.count(tokens[i]))
      if (std::string near = models::one_edit_neighbour(tokens[i], file_.tokens); !near.empty())
        tokens[i] = std::move(near);
    const float* v = vector_of(tokens[i]);
    if (v) x.row(static_cast<Eigen::Index>(i)) = models::ConstMatrixMap<float>(v, 1, dim);
  }
  const models::GoalPrediction p = predictor_.predict(x);
  Goal g;
  g.task = models::goal_task_names()[static_cast<size_t>(p.task)];
  auto named = [&](size_t i) {
    std::string t = file_.vocabulary.type_at(tokens, i);
    if (t.empty())
      if (const float* v = vector_of(tokens[i])) t = nearest_type(v);
    return t;
  };
  const auto goal = models::decode_goal(file_.vocabulary, p.task, p.object_word, p.subject_word, tokens.size(), named);
  g.action = goal[0];
  g.object = goal[1];
  g.subject = goal[2];
  g.object_word = p.object_word;
  g.subject_word = p.subject_word;
  g.confidence[0] = p.probability[0];
  g.confidence[1] = p.probability[1];
  g.confidence[2] = (p.task == 0 || p.task == 4) ? p.probability[0] : p.probability[2];
  return g;
}

}  // namespace gnnav::runtime
