#pragma once
// A trained model as one safetensors file: every parameter tensor (F32, named as in
// parameters.h), the GloVe node features of the vocabulary ("node_features", [N, glove_dim]),
// and metadata (all strings, as safetensors requires):
//   gnnav_format_version   "1"
//   gnnav_config           the ModelConfig as JSON
//   gnnav_vocabulary       the category names in node order, as a JSON array
//   gnnav_calibration      {"a": .., "b": ..}: p = sigmoid(a * g(logit) + b), see Calibration
//   gnnav_checksum         FNV-1a 64 (hex) of the tensor data
//   plus whatever the trainer adds (features source and hash, training-data hash, metrics).
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "gnnav/models/parameters.h"

namespace gnnav::models {

inline constexpr int kModelFormatVersion = 1;

// Platt scaling on a compressed logit: p = sigmoid(a * g(z) + b), g(z) = sign(z) log(1 + |z|).
// g is monotone (rankings and AUC are unchanged) and tames the long tail of confident logits
// (a trained predictor puts easy negatives at -80 and positives near +2), which would otherwise
// dominate the linear fit and misplace the 0.5 threshold.
struct Calibration {
  double a = 1.0, b = 0.0;
  static double compress(double logit);
  double probability(double logit) const;
};

struct ModelFile {
  explicit ModelFile(const ModelConfig& c) : params(c) {}
  ModelParameters params;
  Matrix<float> node_features;  // [vocabulary, glove_dim]; empty with learned features only
  std::vector<std::string> vocabulary;
  Calibration calibration;
  std::map<std::string, std::string> metadata;  // extra keys (gnnav_* keys are set on write)
};

std::string serialize_model(const ModelFile& model);
// Validates everything: the safetensors structure, the version, the config, every tensor's
// presence, dtype and shape, the vocabulary, and the checksum. Throws gnnav::Error.
ModelFile parse_model(std::string_view bytes, const std::string& name);
ModelFile load_model(const std::filesystem::path& path);
void save_model(const std::filesystem::path& path, const ModelFile& model);  // atomic

}  // namespace gnnav::models
