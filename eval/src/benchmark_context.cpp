#include "gnnav/eval/benchmark_context.h"

#include <unordered_map>

#include "gnnav/common/error.h"
#include "gnnav/dataset/category_merge.h"
#include "gnnav/dataset/count_table_reader.h"
#include "gnnav/dataset/graph_builder.h"
#include "gnnav/models/word_vectors.h"
#include "gnnav/runtime/label_mapper.h"
#include "gnnav/sim/floorplans.h"
#include "gnnav/sim/thor_links.h"

namespace gnnav::eval {
namespace fs = std::filesystem;
namespace {

// VG's name -> WordNet sense map beside the count table, for vg-support's matching of THOR
// types onto VG names; empty when the file is not there.
std::unordered_map<std::string, std::string> load_vg_senses(const fs::path& path) {
  if (!fs::exists(path)) return {};
  return dataset::read_object_synsets(path.string());
}

}  // namespace

TypeScores BenchmarkContext::in_domain_for(const sim::ThorScene& scene) const {
  const std::string room = sim::room_type_of(scene.name);
  if (training.empty()) return {};
  std::vector<sim::ThorScene> others;
  for (const auto& s : training)
    if (s.name != scene.name && sim::room_type_of(s.name) == room) others.push_back(s);
  return TypeScores::in_domain(others)[room];
}

PriorInputs BenchmarkContext::inputs(const sim::SearchWorld& world, const std::string& target, uint64_t seed,
                                     runtime::Cell start, const TypeScores* in_domain) const {
  PriorInputs in;
  in.world = &world;
  in.known = sim::known_objects(world.scene(), target, categories);
  in.target = target;
  in.categories = &categories;
  in.seed = seed;
  in.start = start;
  in.model = model;
  in.rooms = rooms.get();
  in.vg_counts = vg_counts ? &*vg_counts : nullptr;
  in.vg_support = vg_support ? &*vg_support : nullptr;
  in.in_domain = in_domain;
  return in;
}

BenchmarkContext make_benchmark_context(const runtime::RuntimeModel& model, const fs::path& data,
                                        const std::vector<const sim::ThorScene*>& scenes,
                                        const BenchmarkContextOptions& options) {
  BenchmarkContext cx;
  cx.model = &model;
  if (options.training) cx.training = sim::load_training_floorplans(data);
  std::optional<models::WordVectors> vectors;
  if (!options.vectors.empty()) vectors = models::WordVectors::load(options.vectors);
  runtime::LabelMapperOptions lo;
  lo.ai2thor_aliases = true;
  const runtime::LabelMapper mapper(model, vectors ? &*vectors : nullptr, lo);
  auto map_scene = [&](const sim::ThorScene& s) {
    for (const auto& o : s.objects)
      if (!cx.categories.count(o.type)) cx.categories[o.type] = mapper.map(o.type).category;
  };
  for (const sim::ThorScene* s : scenes) map_scene(*s);
  for (const auto& s : cx.training) map_scene(s);
  if (!options.room_vectors.empty()) {
    cx.room_vectors = std::make_shared<const models::WordVectors>(models::WordVectors::load(options.room_vectors));
    cx.rooms = std::make_shared<const runtime::RoomPrior>(*cx.room_vectors, model.vocabulary(), options.rooms);
  }
  if (options.vg_counts) {
    dataset::GraphBuildOptions go;
    go.count_files = {options.counts.empty()
                          ? (data / ".." / "vg" / "vg_thor101_pair_counts.tsv").lexically_normal().string()
                          : options.counts};
    go.progress = false;
    cx.vg_counts = TypeScores::vg_counts(dataset::build_cooccurrence_graph(go).graph, model, cx.categories);
  }
  if (options.vg_support) {
    const std::string path = options.support_counts.empty()
                                 ? (data / ".." / "vg" / "vg150_train_triplet_counts.tsv").lexically_normal().string()
                                 : options.support_counts;
    std::vector<std::string> types;
    for (const auto& [type, category] : cx.categories) types.push_back(type);
    const auto senses = load_vg_senses(fs::path(path).parent_path() / "object_synsets.json");
    cx.vg_support = TypeScores::vg_support(dataset::read_count_table(path), types, &senses, &cx.vg_support_matches);
  }
  return cx;
}

}  // namespace gnnav::eval
