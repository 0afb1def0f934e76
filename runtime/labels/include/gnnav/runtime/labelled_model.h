#pragma once
// A model with what maps a detector's labels onto its vocabulary: the model file, the optional
// word vectors (for labels the vocabulary lacks) and the LabelMapper over both, loaded together.
// What every program that takes --model and --vectors needs (gnnav search, serve, eval, the ROS
// node). The mapper refers to the model and the vectors, so the whole stays in place: it can be
// neither copied nor moved.
#include <filesystem>
#include <optional>

#include "gnnav/models/word_vectors.h"
#include "gnnav/runtime/label_mapper.h"
#include "gnnav/runtime/runtime_model.h"

namespace gnnav::runtime {

class LabelledModel {
 public:
  // `vectors` may be empty (no nearest-category fallback). Throws gnnav::Error naming the file.
  LabelledModel(const std::filesystem::path& model, const std::filesystem::path& vectors,
                const LabelMapperOptions& options = {})
      : model_(RuntimeModel::load(model)),
        vectors_(vectors.empty() ? std::nullopt
                                 : std::optional<models::WordVectors>(models::WordVectors::load(vectors))),
        mapper_(model_, vectors_ ? &*vectors_ : nullptr, options) {}
  LabelledModel(const LabelledModel&) = delete;
  LabelledModel& operator=(const LabelledModel&) = delete;

  const RuntimeModel& model() const { return model_; }
  const LabelMapper& mapper() const { return mapper_; }
  const models::WordVectors* vectors() const { return vectors_ ? &*vectors_ : nullptr; }

 private:
  RuntimeModel model_;
  std::optional<models::WordVectors> vectors_;
  LabelMapper mapper_;
};

}  // namespace gnnav::runtime
