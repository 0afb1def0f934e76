#pragma once
// What the evaluations of search (`eval search`) and of the prior (`eval prior`) share, built
// once before any thread starts: the model category of every AI2-THOR type (the label mapper
// caches and is not thread-safe), the in-domain floorplans 1-20, and the VG count table.
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "gnnav/eval/area_priors.h"
#include "gnnav/runtime/room_prior.h"
#include "gnnav/runtime/runtime_model.h"
#include "gnnav/sim/known_map.h"

namespace gnnav::eval {

struct BenchmarkContextOptions {
  std::string vectors;         // word-vector cache: map types the model lacks to the nearest category by GloVe
  std::string counts;          // the VG count table for vg-count; default DATA/../vg/vg_thor101_pair_counts.tsv
  bool vg_counts = false;      // build vg-count's table
  std::string support_counts;  // vg-support's triplet table; default DATA/../vg/vg150_train_triplet_counts.tsv
  bool vg_support = false;     // build vg-support's table
  bool training = false;       // load floorplans 1-20 (the oracle's table, cos-pomdp-est's correlations)
  std::string room_vectors;    // word-vector cache for the product's P(room | target) in homes (room_prior.h)
  runtime::RoomPriorOptions rooms;
};

struct BenchmarkContext {
  const runtime::RuntimeModel* model = nullptr;
  sim::CategoryOf categories;            // every type of the evaluated and the in-domain scenes
  std::vector<sim::ThorScene> training;  // floorplans 1-20 of each room type (when asked for)
  std::optional<TypeScores> vg_counts;
  std::optional<TypeScores> vg_support;
  std::map<std::string, std::string> vg_support_matches;  // THOR type -> "VG name (how)"
  std::shared_ptr<const models::WordVectors> room_vectors;
  std::shared_ptr<const runtime::RoomPrior> rooms;  // with room_vectors: gnn's rooms in a home

  // The oracle's table for a scene: how often each type sits on each fixed type in floorplans
  // 1-20 of its room type, the scene itself left out (so the oracle never reads its own answer).
  TypeScores in_domain_for(const sim::ThorScene& scene) const;
  // The priors' inputs for a search for `target` in `world` from `start`; `in_domain` must
  // outlive them.
  PriorInputs inputs(const sim::SearchWorld& world, const std::string& target, uint64_t seed, runtime::Cell start,
                     const TypeScores* in_domain) const;
};

// `data` is ../shared/data/thor; `scenes` are the evaluated floorplans. Mapping: the runtime's
// LabelMapper with the built-in AI2-THOR 5.0 aliases, and GloVe only when `vectors` is given.
BenchmarkContext make_benchmark_context(const runtime::RuntimeModel& model, const std::filesystem::path& data,
                                        const std::vector<const sim::ThorScene*>& scenes,
                                        const BenchmarkContextOptions& options);

}  // namespace gnnav::eval
