#include "gnnav/runtime/label_mapper.h"

#include <cmath>
#include <optional>

#include "gnnav/common/error.h"

std::string_view gnnav_ai2thor_type_aliases();  // compiled in (gnnav_embed_file)

namespace gnnav::runtime {

std::string_view ai2thor_type_aliases() { return gnnav_ai2thor_type_aliases(); }

const char* mapping_name(LabelMapping::How how) {
  switch (how) {
    case LabelMapping::How::kExact: return "exact";
    case LabelMapping::How::kNormalized: return "normalized";
    case LabelMapping::How::kWordNet: return "wordnet";
    case LabelMapping::How::kHead: return "head";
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
  if (options_.wordnet)
    matcher_ = std::make_unique<names::VocabularyMatcher>(model.vocabulary(), *normalizer_, options_.matching);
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

LabelMapping LabelMapper::cached(std::string_view label, bool open) const {
  auto& cache = open ? target_cache_ : cache_;
  const std::string key(label);
  if (auto it = cache.find(key); it != cache.end()) return it->second;
  LabelMapping m = map_words(label, /*whole_phrase=*/true, open);
  cache.emplace(key, m);
  return m;
}

LabelMapping LabelMapper::map(std::string_view label) const { return cached(label, /*open=*/false); }

LabelMapping LabelMapper::map_target(std::string_view label) const { return cached(label, /*open=*/true); }

namespace {

void set_category(LabelMapping& m, const RuntimeModel& model, int32_t c, LabelMapping::How how) {
  m.category = c;
  m.category_name = model.vocabulary()[static_cast<size_t>(c)];
  m.how = how;
}

}  // namespace

LabelMapping LabelMapper::map_words(std::string_view label, bool whole_phrase, bool open) const {
  LabelMapping m;
  m.label = std::string(label);
  if (auto c = model_.category(label)) {
    set_category(m, model_, *c, LabelMapping::How::kExact);
    return m;
  }
  m.normalized = normalizer_->canonical(label);
  if (auto n = model_.category(m.normalized)) {
    set_category(m, model_, *n, LabelMapping::How::kNormalized);
    return m;
  }
  if (map_wordnet(m, /*relatives=*/false)) return m;
  if (!whole_phrase) return m;
  if (map_head(m, /*relatives=*/false) || map_nearest(m, options_.min_similarity) || !open) return m;
  if (map_wordnet(m, /*relatives=*/true) || map_head(m, /*relatives=*/true)) return m;
  map_nearest(m, options_.last_similarity);
  return m;
}

bool LabelMapper::map_head(LabelMapping& m, bool relatives) const {
  const size_t space = m.normalized.rfind(' ');
  if (!matcher_ || space == std::string::npos) return false;
  const std::string head = m.normalized.substr(space + 1);
  LabelMapping h = map_words(head, /*whole_phrase=*/false, /*open=*/false);
  if (h.category < 0 && relatives) {
    h.normalized = normalizer_->canonical(head);
    map_wordnet(h, /*relatives=*/true);
  }
  if (h.category < 0) return false;
  set_category(m, model_, h.category, LabelMapping::How::kHead);
  m.rule = "head \"" + head + "\": " + mapping_name(h.how) + (h.rule.empty() ? "" : ", " + h.rule);
  return true;
}

bool LabelMapper::map_wordnet(LabelMapping& m, bool relatives) const {
  if (!matcher_ || m.normalized.empty()) return false;
  const names::VocabularyMatch w = relatives ? best_relative(m.normalized) : matcher_->match(m.normalized);
  const auto c = w.how == names::VocabularyMatch::How::kNone ? std::nullopt : model_.category(w.name);
  if (!c) return false;
  set_category(m, model_, *c, LabelMapping::How::kWordNet);
  m.rule = std::string(names::match_name(w.how)) + (w.via.empty() ? "" : " via " + w.via) + ", " +
           std::to_string(w.steps) + (w.steps == 1 ? " step" : " steps");
  return true;
}

names::VocabularyMatch LabelMapper::best_relative(const std::string& normalized) const {
  Eigen::VectorXf v;
  if (!label_vector(normalized, v)) return matcher_->relative(normalized);
  names::VocabularyMatch best;
  double best_score = -1e300;
  for (names::VocabularyMatch& r : matcher_->relatives(normalized)) {
    const auto c = model_.category(r.name);
    if (!c) continue;
    const double score = unit_features_.row(*c).dot(v) - options_.relative_step_cost * r.steps;
    if (score > best_score) best_score = score, best = std::move(r);
  }
  return best;
}

bool LabelMapper::label_vector(const std::string& normalized, Eigen::VectorXf& v) const {
  if (unit_features_.rows() == 0 || normalized.empty()) return false;
  v.resize(vectors_->dim());
  // Only a label with at least one known word says anything; the hash fallback would match at
  // random.
  if (!vectors_->phrase_vector(normalized, v.data()) || v.norm() <= 0) return false;
  v.normalize();
  return true;
}

bool LabelMapper::map_nearest(LabelMapping& m, double min_similarity) const {
  Eigen::VectorXf v;
  if (!label_vector(m.normalized, v)) return false;
  Eigen::Index best = 0;
  const double sim = (unit_features_ * v).maxCoeff(&best);
  if (sim < min_similarity) return false;
  set_category(m, model_, static_cast<int32_t>(best), LabelMapping::How::kNearest);
  m.similarity = sim;
  return true;
}

}  // namespace gnnav::runtime
