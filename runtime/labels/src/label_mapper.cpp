#include "gnnav/runtime/label_mapper.h"

#include <cmath>

#include "gnnav/common/error.h"

std::string_view gnnav_ai2thor_type_aliases();  // compiled in (gnnav_embed_file)

namespace gnnav::runtime {

std::string_view ai2thor_type_aliases() { return gnnav_ai2thor_type_aliases(); }

const char* mapping_name(LabelMapping::How how) {
  switch (how) {
    case LabelMapping::How::kExact: return "exact";
    case LabelMapping::How::kNormalized: return "normalized";
    case LabelMapping::How::kNearest: return "nearest";
    case LabelMapping::How::kUnmapped: return "unmapped";
  }
  return "?";
}

LabelMapper::LabelMapper(const RuntimeModel& model, const models::WordVectors* vectors, LabelMapperOptions options)
    : model_(model), vectors_(vectors), options_(std::move(options)) {
  if (options_.ai2thor_aliases)
    aliases_.load_text(ai2thor_type_aliases(), "ai2thor_type_aliases.txt", options_.normalization.split_camel_case);
  for (const auto& f : options_.alias_files) aliases_.load(f, options_.normalization.split_camel_case);
  normalizer_ = std::make_unique<names::NameNormalizer>(&aliases_, options_.normalization);
  const auto& feats = model.file().node_features;
  if (vectors_ != nullptr && feats.size() > 0) {
    if (vectors_->dim() != feats.cols())
      throw Error("label mapper: the word vectors have " + std::to_string(vectors_->dim()) +
                  " dimensions, the model's features " + std::to_string(feats.cols()));
    unit_features_ = feats;
    for (Eigen::Index i = 0; i < unit_features_.rows(); ++i) {
      const float n = unit_features_.row(i).norm();
      if (n > 0) unit_features_.row(i) /= n;
    }
  }
}

LabelMapping LabelMapper::map(std::string_view label) const {
  const std::string key(label);
  if (auto it = cache_.find(key); it != cache_.end()) return it->second;
  LabelMapping m;
  m.label = key;
  auto set = [&](int32_t c, LabelMapping::How how) {
    m.category = c;
    m.category_name = model_.vocabulary()[static_cast<size_t>(c)];
    m.how = how;
  };
  if (auto c = model_.category(label)) {
    set(*c, LabelMapping::How::kExact);
  } else {
    m.normalized = normalizer_->canonical(label);
    if (auto n = model_.category(m.normalized)) {
      set(*n, LabelMapping::How::kNormalized);
    } else if (unit_features_.rows() > 0 && !m.normalized.empty()) {
      Eigen::VectorXf v(vectors_->dim());
      // Only a label with at least one known word says anything; the hash fallback would
      // match at random.
      if (vectors_->phrase_vector(m.normalized, v.data()) && v.norm() > 0) {
        v.normalize();
        Eigen::Index best = 0;
        const double sim = (unit_features_ * v).maxCoeff(&best);
        if (sim >= options_.min_similarity) {
          set(static_cast<int32_t>(best), LabelMapping::How::kNearest);
          m.similarity = sim;
        }
      }
    }
  }
  cache_.emplace(key, m);
  return m;
}

}  // namespace gnnav::runtime
