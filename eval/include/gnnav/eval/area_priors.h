#pragma once
// The priors the evaluation gives the one searcher (runtime/search/searcher.h): the learned
// model (the product) and its ablations and references. The searcher's driving, looking and
// verification are the same for every one; only the shares of the areas differ, so a
// comparison on identical episodes isolates what the prior buys.
//
//   gnn           the runtime's ModelPrior: the model's shares of the known objects for the
//                 target, ranked again with every detection made on the way, weighed against
//                 the drive (the product)
//   gnn-prior     the same shares, the next area by share alone whatever the drive (what
//                 weighing the drive buys)
//   gnn-noupdate  gnn's first shares, never updated by detections
//   shuffle       a random order (seeded per episode), by it alone whatever the drive: the
//                 floor
//   nearest       equal shares: the searcher then takes the nearest area not yet seen (what the
//                 prior buys over no prior)
//   vg-count      shares by the Visual Genome relationship count between the target and the
//                 object's type (TypeScores from the VG count graph)
//   vg-support    shares by how often Visual Genome has anything resting on, in or hanging
//                 from the object's type, whatever the target (TypeScores::vg_support): big
//                 support surfaces first, the zero-shot baseline a target-aware prior has to beat
//   popular       shares by how often anything sits in or on the object's type in floorplans
//                 1-20 of the room type (the oracle's table summed over targets): the in-domain
//                 target-blind reference; what a target-aware prior must beat where it matters
//   oracle        shares by how often the target's type sits in or on the object's type in
//                 floorplans 1-20 of the room type (TypeScores::in_domain): an in-domain
//                 reference, never a product default
//   truth         the known objects that hold an instance of the target (its
//                 parentReceptacles) first: reading the answer, the ceiling of what any prior
//                 can buy in this simulator; a reference, never a method
//   room-first    in a home, the known objects of the rooms that hold a visible instance of
//                 the target first, in a random order, then the rest in a random order, by the
//                 order alone like shuffle: reading the answer's room, a reference, never a
//                 method (in one room it is shuffle)
// Table scores become shares in proportion, with a floor of 1% of the best (runtime::FixedPrior).
#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <unordered_map>
#include <utility>
#include <vector>

#include "gnnav/dataset/cooccurrence_graph.h"
#include "gnnav/dataset/count_table_reader.h"
#include "gnnav/runtime/area_prior.h"
#include "gnnav/runtime/home_memory.h"
#include "gnnav/runtime/runtime_model.h"
#include "gnnav/runtime/searcher.h"
#include "gnnav/sim/known_map.h"
#include "gnnav/sim/search_world.h"

namespace gnnav::eval {

// A score per (target type, furniture type): how strongly the two go together. 0 when absent.
class TypeScores {
 public:
  void add(const std::string& target, const std::string& furniture, double value) {
    scores_[{target, furniture}] += value;
    totals_[furniture] += value;
  }
  // A score the furniture type has for every target.
  void add_for_every_target(const std::string& furniture, double value) { every_target_[furniture] += value; }
  double get(const std::string& target, const std::string& furniture) const;
  // The furniture's score summed over every target added (add_for_every_target's aside).
  double total(const std::string& furniture) const;
  size_t size() const { return scores_.size(); }

  // The VG count graph's relationship count (summed over predicates) between the categories of
  // every pair of the given types, through the model's mapping of types onto its vocabulary
  // and the graph's category names. Pairs the graph has no edge for score 0.
  static TypeScores vg_counts(const dataset::CooccurrenceGraph& graph, const runtime::RuntimeModel& model,
                              const sim::CategoryOf& categories);
  // Per room type, how many instances of each pickupable type have an object of each fixed
  // type among their parentReceptacles, over the given scenes (floorplans 1-20).
  static std::map<std::string, TypeScores> in_domain(const std::vector<sim::ThorScene>& scenes);
  // The support prior, the same for every target: for each of `types`, how many relationships
  // of a subject-predicate-object table (vg150_train_triplet_counts.tsv) have a support
  // predicate (dataset::default_support_predicates) and it as their object. Types are matched
  // onto the table's object names by names::VocabularyMatcher (CounterTop -> counter, Desk ->
  // table), with the names' WordNet senses from `senses` (VG's object_synsets.json) when given;
  // `matches`, when given, receives type -> "name (how)" for the report.
  static TypeScores vg_support(const dataset::CountTable& table, const std::vector<std::string>& types,
                               const std::unordered_map<std::string, std::string>* senses = nullptr,
                               std::map<std::string, std::string>* matches = nullptr);

 private:
  std::map<std::pair<std::string, std::string>, double> scores_;
  std::map<std::string, double> every_target_;
  std::map<std::string, double> totals_;
};

// What the priors need; each reads only its own part.
struct PriorInputs {
  const sim::SearchWorld* world = nullptr;
  std::vector<int> known;  // sim::known_objects(): THOR object indices
  std::string target;
  const sim::CategoryOf* categories = nullptr;
  uint64_t seed = 0;                             // shuffle, and the order of ties
  runtime::Cell start;                           // nearest's order of ties in a ranking: by drive from here
  const runtime::RuntimeModel* model = nullptr;  // gnn, gnn-prior, gnn-noupdate
  const runtime::RoomPrior* rooms = nullptr;     // the same, in a home: P(room | target) (room_prior.h)
  const TypeScores* vg_counts = nullptr;         // vg-count
  const TypeScores* vg_support = nullptr;        // vg-support
  const TypeScores* in_domain = nullptr;         // oracle and popular: the world's room type's table
  const runtime::HomeMemory* memory = nullptr;   // weigh the areas by the home's memory too (searcher.h)
  double memory_day = 0;                         // the day of this search, on the memory's clock
};

// The names above, in that order.
const std::vector<std::string>& area_priors();
// Throws gnnav::Error for an unknown name or a missing input.
std::unique_ptr<runtime::AreaPrior> make_area_prior(const std::string& name, const PriorInputs& inputs);
// The searcher's options for a prior: `base`, with the drive not weighed for gnn-prior, shuffle and
// room-first.
runtime::SearcherOptions searcher_options_for(const std::string& name, runtime::SearcherOptions base);

}  // namespace gnnav::eval
