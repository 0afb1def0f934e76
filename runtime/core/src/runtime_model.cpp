#include "gnnav/runtime/runtime_model.h"

#include "gnnav/models/gat_model.h"
#include "gnnav/models/message_graph.h"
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

namespace {

RuntimeModel::CategoryTables compute_category_tables(const models::ModelFile& file) {
  const auto& config = file.params.config;
  models::PlainContext<float> ctx;
  const auto params = models::bind_parameters(ctx, file.params);
  const int glove = config.uses_glove() ? ctx.constant(file.node_features) : -1;
  const int projection = ctx.linear(models::node_features(ctx, config, params, glove), params.lin[0]);
  const auto vocab = static_cast<int32_t>(file.vocabulary.size());
  const auto no_joins = models::MessageGraph::from_undirected(vocab, {}, config.self_loops);
  const int alone = models::encode_projected(ctx, config, params, projection, no_joins);
  return {ctx.value(projection), ctx.value(alone)};
}

}  // namespace

std::shared_ptr<const RuntimeModel::CategoryTables> RuntimeModel::category_tables() const {
  std::call_once(tables_->once, [&] { tables_->tables = compute_category_tables(model_); });
  return {tables_, &tables_->tables};  // shares the ownership of the once-cell
}

}  // namespace gnnav::runtime
