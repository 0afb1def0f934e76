#include "gnnav/models/model_file.h"

#include <cmath>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"
#include "gnnav/models/model_metadata.h"
#include "gnnav/models/safetensors.h"

namespace gnnav::models {

double Calibration::compress(double z) { return z >= 0 ? std::log1p(z) : -std::log1p(-z); }

double Calibration::probability(double logit) const { return 1.0 / (1.0 + std::exp(-(a * compress(logit) + b))); }

std::string serialize_model(const ModelFile& m) {
  std::vector<TensorToWrite> tensors;
  const auto& values = m.params.values;
  for (const TensorSpec& t : m.params.layout.tensors())
    tensors.push_back({t.name,
                       "F32",
                       {t.rows, t.cols},
                       std::string_view(reinterpret_cast<const char*>(values.data() + t.offset), t.size() * 4)});
  if (m.node_features.size() > 0)
    tensors.push_back({"node_features",
                       "F32",
                       {m.node_features.rows(), m.node_features.cols()},
                       std::string_view(reinterpret_cast<const char*>(m.node_features.data()),
                                        static_cast<size_t>(m.node_features.size()) * 4)});
  uint64_t h = 0xcbf29ce484222325ull;
  for (const auto& t : tensors) h = fnv1a64(t.data, h);
  std::map<std::string, std::string> meta = m.metadata;
  meta["gnnav_format_version"] = std::to_string(kModelFormatVersion);
  meta["gnnav_config"] = m.params.config.to_json();
  meta["gnnav_vocabulary"] = string_array_json(m.vocabulary);
  JsonWriter c(0);
  c.begin_object().field("a", m.calibration.a).field("b", m.calibration.b).end_object();
  meta["gnnav_calibration"] = c.str();
  meta["gnnav_checksum"] = hex64(h);
  return serialize_safetensors(tensors, meta);
}

ModelFile parse_model(std::string_view bytes, const std::string& name) {
  const SafetensorsFile f = parse_safetensors(bytes, name);
  const ModelMetadata meta(f.metadata, name, "gnnav model");
  meta.require_version("model", std::to_string(kModelFormatVersion));
  ModelFile m(ModelConfig::from_json(meta.at("gnnav_config"), name + " (gnnav_config)"));
  m.vocabulary = meta.strings("gnnav_vocabulary");
  const JsonValue cal = JsonValue::parse(meta.at("gnnav_calibration"), name + " (gnnav_calibration)");
  const JsonValue *a = cal.find("a"), *b = cal.find("b");
  if (!cal.is(JsonValue::Type::kObject) || a == nullptr || b == nullptr || !a->is(JsonValue::Type::kNumber) ||
      !b->is(JsonValue::Type::kNumber))
    meta.fail("gnnav_calibration must be {\"a\": number, \"b\": number}");
  m.calibration = {a->number(), b->number()};
  uint64_t h = 0xcbf29ce484222325ull;
  auto take = [&](const std::string& tensor, int64_t rows, int64_t cols, float* out) {
    read_f32_tensor(f, name, tensor, rows, cols, out, h);
  };
  for (const TensorSpec& t : m.params.layout.tensors()) take(t.name, t.rows, t.cols, m.params.values.data() + t.offset);
  const int64_t n = static_cast<int64_t>(m.vocabulary.size());
  if (m.params.config.uses_glove()) {
    m.node_features.resize(n, m.params.config.glove_dim);
    take("node_features", n, m.params.config.glove_dim, m.node_features.data());
  }
  if (m.params.config.uses_learned() && m.params.config.num_nodes != n)
    meta.fail("the learned embedding has " + std::to_string(m.params.config.num_nodes) + " rows but the vocabulary " +
              std::to_string(n) + " names");
  const size_t expected = m.params.layout.tensors().size() + (m.params.config.uses_glove() ? 1 : 0);
  if (f.tensors.size() != expected) meta.fail("unexpected extra tensors in the file");
  meta.require_checksum(h);
  // The trainer's own gnnav_ keys (training data, features, metrics) are kept.
  m.metadata =
      meta.extras({"gnnav_format_version", "gnnav_config", "gnnav_vocabulary", "gnnav_calibration", "gnnav_checksum"});
  return m;
}

ModelFile load_model(const std::filesystem::path& path) {
  const std::string bytes = read_whole_file(path);
  return parse_model(bytes, path.string());
}

void save_model(const std::filesystem::path& path, const ModelFile& model) {
  write_file_atomically(path, serialize_model(model));
}

}  // namespace gnnav::models
