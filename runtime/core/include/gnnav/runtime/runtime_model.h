#pragma once
// A trained model as the robot holds it: the safetensors file read through a read-only memory
// map and validated completely (models::parse_model: header length, JSON, dtypes, shapes
// against the config, offsets in bounds without overlaps or gaps, format version, checksum)
// before anything is used. Every corruption is a gnnav::Error naming the file and, where there
// is one, the byte offset; nothing is read outside the file.
#include <cstdint>
#include <filesystem>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>

#include "gnnav/models/model_file.h"
#include "gnnav/models/tensor.h"

namespace gnnav::runtime {

class RuntimeModel {
 public:
  static RuntimeModel load(const std::filesystem::path& path);
  // The same from bytes already in memory (tests, fuzzing, a model received over the wire).
  static RuntimeModel from_bytes(std::string_view bytes, const std::string& name);

  const models::ModelFile& file() const { return model_; }
  const models::ModelConfig& config() const { return model_.params.config; }
  const std::vector<std::string>& vocabulary() const { return model_.vocabulary; }
  // The node index of a vocabulary category (exact, already normalised name).
  std::optional<int32_t> category(std::string_view name) const;

  // What every link predictor of this model starts from: each category's first-layer
  // projection [vocabulary, H0*F0] (models::encode_projected's Z0 table) and each category
  // encoded alone [vocabulary, out] (the target's embedding). They are a function of the
  // weights only, so they are computed once, on first use, and shared by every predictor and
  // every copy of this model: computed per session (a GEMM and a GAT pass over the whole
  // vocabulary for every episode) they were over half of an object-search benchmark's time.
  // Thread-safe; a computation that throws is tried again on the next call. The pointer keeps
  // the tables alive after the model is gone or assigned anew.
  struct CategoryTables {
    models::Matrix<float> projection, alone;
  };
  std::shared_ptr<const CategoryTables> category_tables() const;

 private:
  explicit RuntimeModel(models::ModelFile m);
  models::ModelFile model_;
  std::unordered_map<std::string, int32_t> index_;
  struct TablesOnce {
    std::once_flag once;
    CategoryTables tables;
  };
  std::shared_ptr<TablesOnce> tables_ = std::make_shared<TablesOnce>();
};

}  // namespace gnnav::runtime
