#pragma once
// The order in which the GNN-Nav agent visits the known furniture. The agent's driving and
// stopping are fixed (search_agents.h); only this order differs between the learned prior and
// its ablations, so a comparison on identical episodes isolates what the prior buys.
//
//   gnn           the runtime's SearchSession: the model ranks the known objects for the
//                 target, and every detection made on the way is added to the scene graph
//                 before it ranks again; the next area is the one with the most expected
//                 progress per step, share / (drive steps + look_cost) (the product)
//   gnn-prior     the same, by the model's share alone, whatever the drive (its ablation:
//                 what weighing the drive buys; `nearest` is the drive alone)
//   gnn-noupdate  gnn-prior's first ranking, never updated by detections
//   shuffle       a random order (seeded per episode)
//   nearest       the unvisited object nearest the robot by driving distance, each time
//   vg-count      by the Visual Genome relationship count between the target and the object's
//                 type (TypeScores from the VG count graph), ties in a random order
//   vg-support    by how often Visual Genome has anything resting on, in or hanging from the
//                 object's type, whatever the target (TypeScores::vg_support): big support
//                 surfaces first, the zero-shot baseline a target-aware prior has to beat
//   oracle        by how often the target's type sits in or on the object's type in floorplans
//                 1-20 of the room type (TypeScores::in_domain): an in-domain reference, never a
//                 product default; ties in a random order
//   truth         the known objects that hold an instance of the target (its parentReceptacles)
//                 first, then a random order: the ceiling of what any ordering can buy in this
//                 simulator, reading the answer; a reference, never a method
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
#include "gnnav/eval/known_map.h"
#include "gnnav/eval/search_world.h"
#include "gnnav/runtime/home_memory.h"
#include "gnnav/runtime/runtime_model.h"
#include "gnnav/runtime/search_session.h"

namespace gnnav::eval {

// A score per (target type, furniture type): how strongly the two go together. 0 when absent.
class TypeScores {
 public:
  void add(const std::string& target, const std::string& furniture, double value) {
    scores_[{target, furniture}] += value;
  }
  // A score the furniture type has for every target.
  void add_for_every_target(const std::string& furniture, double value) { every_target_[furniture] += value; }
  double get(const std::string& target, const std::string& furniture) const;
  size_t size() const { return scores_.size(); }

  // The VG count graph's relationship count (summed over predicates) between the categories of
  // every pair of the given types, through the model's mapping of types onto its vocabulary
  // and the graph's category names. Pairs the graph has no edge for score 0.
  static TypeScores vg_counts(const dataset::CooccurrenceGraph& graph, const runtime::RuntimeModel& model,
                              const CategoryOf& categories);
  // Per room type, how many instances of each pickupable type have an object of each fixed
  // type among their parentReceptacles, over the given scenes (floorplans 1-20).
  static std::map<std::string, TypeScores> in_domain(const std::vector<ThorScene>& scenes);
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
};

// One known object's place in a ranking.
struct AreaScore {
  int known = -1;    // index into the known list
  double score = 0;  // in [0, 1]: for the model orderings, runtime::Ranked::share (the support head's share, else the
                     // calibrated link probability)
  std::vector<int> because;  // the model's explanation: known objects whose attention weighed most
};

class AreaOrdering {
 public:
  virtual ~AreaOrdering() = default;
  // The next known object to search (an index into the known list) that was not given before,
  // from the robot's cell; -1 when every one has been given.
  virtual int next(runtime::Cell robot) = 0;
  // What the robot detected since the last next(); only orderings that learn read it.
  virtual void observe(const std::vector<runtime::Detection>&) {}
  // The ranking behind the last next(), best first.
  virtual std::vector<AreaScore> ranking() const = 0;
  // Where on the last next()'s object to look, (x, z): the spot a home's memory last found the
  // target at; none without a memory (the agent then looks at the object as a whole).
  virtual std::optional<std::array<double, 2>> spot() const { return std::nullopt; }
};

// What the orderings need; each reads only its own part.
struct OrderingInputs {
  const SearchWorld* world = nullptr;
  std::vector<int> known;  // known_objects(): THOR object indices
  std::string target;
  const CategoryOf* categories = nullptr;
  uint64_t seed = 0;                                      // shuffle and tie-breaking
  const runtime::RuntimeModel* model = nullptr;           // gnn, gnn-prior, gnn-noupdate
  double look_cost = runtime::SearchOptions{}.look_cost;  // gnn: steps an area costs beyond the drive
  bool prior_only = false;                 // gnn ranks as gnn-prior (the prior benchmark: no robot, no drive)
  const TypeScores* vg_counts = nullptr;   // vg-count
  const TypeScores* vg_support = nullptr;  // vg-support
  const TypeScores* in_domain = nullptr;   // oracle: the world's room type's table
  const runtime::HomeMemory* memory =
      nullptr;            // gnn, gnn-prior: rank by the home's memory too (known objects keyed by their THOR id)
  double memory_day = 0;  // the day of this search, on the memory's clock
};

// The names above, in that order.
const std::vector<std::string>& area_orderings();
// Throws gnnav::Error for an unknown name or a missing input.
std::unique_ptr<AreaOrdering> make_ordering(const std::string& name, const OrderingInputs& inputs);

}  // namespace gnnav::eval
