#include "gnnav/runtime/runtime_model.h"

#include "gnnav/runtime/mapped_file.h"

namespace gnnav::runtime {

RuntimeModel::RuntimeModel(models::ModelFile m) : model_(std::move(m)) {
  index_.reserve(model_.vocabulary.size());
  for (size_t i = 0; i < model_.vocabulary.size(); ++i) index_.emplace(model_.vocabulary[i], static_cast<int32_t>(i));
}

RuntimeModel RuntimeModel::load(const std::filesystem::path& path) {
  const MappedFile file(path);
  return RuntimeModel(models::parse_model(file.bytes(), path.string()));
}

RuntimeModel RuntimeModel::from_bytes(std::string_view bytes, const std::string& name) {
  return RuntimeModel(models::parse_model(bytes, name));
}

std::optional<int32_t> RuntimeModel::category(std::string_view name) const {
  auto it = index_.find(std::string(name));
  if (it == index_.end()) return std::nullopt;
  return it->second;
}

}  // namespace gnnav::runtime
