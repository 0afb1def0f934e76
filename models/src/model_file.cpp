#include "gnnav/models/model_file.h"

#include <cmath>

#include "gnnav/common/atomic_output.h"
#include "gnnav/common/error.h"
#include "gnnav/common/hash.h"
#include "gnnav/common/json_value.h"
#include "gnnav/common/json_writer.h"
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
  JsonWriter v(0);
  v.begin_array();
  for (const auto& s : m.vocabulary) v.value(s);
  v.end_array();
  meta["gnnav_vocabulary"] = v.str();
  JsonWriter c(0);
  c.begin_object().field("a", m.calibration.a).field("b", m.calibration.b).end_object();
  meta["gnnav_calibration"] = c.str();
  meta["gnnav_checksum"] = hex64(h);
  return serialize_safetensors(tensors, meta);
}

ModelFile parse_model(std::string_view bytes, const std::string& name) {
  const SafetensorsFile f = parse_safetensors(bytes, name);
  auto fail = [&](const std::string& what) { throw Error(name + ": " + what); };
  auto meta = [&](const char* key) -> const std::string& {
    auto it = f.metadata.find(key);
    if (it == f.metadata.end()) fail(std::string("not a gnnav model: metadata has no ") + key);
    return it->second;
  };
  if (meta("gnnav_format_version") != std::to_string(kModelFormatVersion))
    fail("model format version " + meta("gnnav_format_version") + ", this gnnav reads version " +
         std::to_string(kModelFormatVersion));
  ModelFile m(ModelConfig::from_json(meta("gnnav_config"), name + " (gnnav_config)"));
  const JsonValue vocab = JsonValue::parse(meta("gnnav_vocabulary"), name + " (gnnav_vocabulary)");
  if (!vocab.is(JsonValue::Type::kArray)) fail("gnnav_vocabulary must be a JSON array");
  for (const JsonValue& s : vocab.array()) {
    if (!s.is(JsonValue::Type::kString)) fail("gnnav_vocabulary must hold strings");
    m.vocabulary.push_back(s.string());
  }
  const JsonValue cal = JsonValue::parse(meta("gnnav_calibration"), name + " (gnnav_calibration)");
  const JsonValue *a = cal.find("a"), *b = cal.find("b");
  if (!cal.is(JsonValue::Type::kObject) || a == nullptr || b == nullptr || !a->is(JsonValue::Type::kNumber) ||
      !b->is(JsonValue::Type::kNumber))
    fail("gnnav_calibration must be {\"a\": number, \"b\": number}");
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
    fail("the learned embedding has " + std::to_string(m.params.config.num_nodes) + " rows but the vocabulary " +
         std::to_string(n) + " names");
  const size_t expected = m.params.layout.tensors().size() + (m.params.config.uses_glove() ? 1 : 0);
  if (f.tensors.size() != expected) fail("unexpected extra tensors in the file");
  if (hex64(h) != meta("gnnav_checksum")) fail("checksum mismatch: the tensor data is corrupted");
  for (const auto& [k, v] : f.metadata)
    if (k.rfind("gnnav_", 0) != 0 || (k != "gnnav_format_version" && k != "gnnav_config" && k != "gnnav_vocabulary" &&
                                      k != "gnnav_calibration" && k != "gnnav_checksum"))
      m.metadata[k] = v;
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
