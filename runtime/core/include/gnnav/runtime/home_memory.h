#pragma once
// What the robot has learned about one home: where it found each object type, and where it
// looked and did not, combined with the VG prior as a Bayesian update.
//
// The model. For an object type L and the home's furniture (the places), where an instance of
// L rests on a given day is a draw from a categorical θ over the places, and θ has a Dirichlet
// prior whose pseudo-counts are the prior's shares (the model's ranking, SearchSession's
// Ranked::share), normalised over the candidate places and scaled by `prior_strength`:
//     α_p = prior_strength · share_p / Σ_q share_q.
// Each record of L is applied in time order with the weight w = 0.5^((now - day) / half_life_days),
// so an old find loses to a newer one:
//   - found at p (a detection of L was in, on or near p):   α_p += w
//   - searched p, no L there (negative evidence): the censored draw "not at p", whose exact
//     posterior mean is that of adding, to every other place q, the fraction
//         α_q += m · α_q / (Σα - α_p),   m = w · miss_weight,
//     and nothing to p (a detector misses things: miss_weight < 1 counts a look as part of one).
// The belief is the posterior mean, α_p / Σα. A type with no record at any candidate place keeps
// the prior's shares exactly, so a robot with an empty memory searches as one without.
//
// Records are kept per day, deduplicated: the same (type, place, day, kind) counts once, and a
// find of (type, place) on a day overrides a miss of it on the same day (another search looked
// there and did not see it). A place is a furniture instance, named by SceneObject::key (the
// map's instance id) or, for an object without one, by its label and position to 0.1 m.
//
// The home. A memory belongs to one home, named by a fingerprint of its furniture (the stationary
// objects' place names). A memory file made in another home is refused (home_memory_file.h).
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "gnnav/runtime/scene_graph.h"

namespace gnnav::runtime {

struct HomeMemoryOptions {
  double prior_strength = 1.0;  // the prior's pseudo-counts per type in all (Dirichlet α = strength · share)
  double half_life_days = 3.0;  // a record's weight halves every this many days
  double miss_weight = 0.5;     // a look that did not see the type counts as this part of one observation
  // Chosen on floorplans 1-20 (docs/eval.md, `gnnav eval memory`); validate() checks the ranges.
  void validate() const;
};

enum class MemoryKind : uint8_t { kFound = 0, kMissed = 1 };

struct MemoryRecord {
  MemoryRecord() = default;
  MemoryRecord(std::string label_, std::string place_, double day_, MemoryKind kind_,
               std::optional<Eigen::Vector3f> position_ = std::nullopt)
      : label(std::move(label_)), place(std::move(place_)), day(day_), kind(kind_), position(position_) {}
  std::string label;  // the object type, as the detector says it
  std::string place;  // place_key() of the furniture instance
  double day = 0;     // when (days, on the caller's clock; eval: the day index)
  MemoryKind kind = MemoryKind::kFound;
  std::optional<Eigen::Vector3f> position;  // a find: where it was (world frame, metres)
};

// The name of a place in memory: the object's key, else "label@x,z" (metres, to 0.1 m).
std::string place_key(const SceneObject& o);
// The fingerprint of a home: FNV-1a over the sorted place keys of its stationary objects.
uint64_t home_fingerprint(const SceneGraph& home);

// The stationary object a detection at `position` is in, on or near (scene id), or -1 when none
// is within max_m: its parent when that is stationary; else the stationary object at the least
// distance: to its box (vertically, from below its bottom or above its top plus 0.4 m, where
// things rest), or without a box to its centre less 0.5 m; the smaller box on a tie (a drawer
// within a counter).
int attribute_place(const SceneGraph& scene, const Eigen::Vector3f& position, int parent, double max_m = 0.5);

class HomeMemory {
 public:
  explicit HomeMemory(uint64_t fingerprint = 0, HomeMemoryOptions options = {});

  uint64_t fingerprint() const { return fingerprint_; }
  const HomeMemoryOptions& options() const { return options_; }
  void set_options(const HomeMemoryOptions& options);

  // Adds records (deduplicated as in the header), in order.
  void add(const MemoryRecord& record);
  void add(const std::vector<MemoryRecord>& records);
  // Forgets a type (every record of `label`); forget_all() everything. Returns records removed.
  size_t forget(std::string_view label);
  size_t forget_all();

  // The belief over `places` (place keys) where `label` rests at day `now`, from the prior's
  // `shares` (one per place; normalised here): the posterior mean of the header's model.
  // Places missing from memory keep their pseudo-counts. Returns `shares` unchanged when memory
  // has no record of `label` at any of the places.
  std::vector<double> belief(std::string_view label, const std::vector<std::string>& places,
                             const std::vector<double>& shares, double now) const;
  // Where `label` was last found at `place` (the latest find with a position), if ever.
  std::optional<Eigen::Vector3f> last_position(std::string_view label, std::string_view place) const;
  // The types memory has found at a place (what a look there is expected to see again).
  std::vector<std::string> labels_at(std::string_view place) const;

  const std::vector<MemoryRecord>& records() const { return records_; }
  size_t size() const { return records_.size(); }
  bool empty() const { return records_.empty(); }
  double latest_day() const;

 private:
  uint64_t fingerprint_;
  HomeMemoryOptions options_;
  std::vector<MemoryRecord> records_;  // in the order added (time order within a type when added so)
  std::unordered_map<std::string, std::vector<size_t>> by_label_;
  std::unordered_map<std::string, size_t> same_day_;  // (type, place, day) -> its record
  static std::string day_key(const MemoryRecord& r);
  void reindex();
};

// Collects what one search saw as memory records: a find for every detection at a place (once
// per type and place), and a miss for every place the search looked at, for the target and for
// every type memory expected there, that was not seen there. SearchSession keeps one; an
// evaluation that watches every observation can keep its own.
class MemoryRecorder {
 public:
  // `memory` (may be null) says what each place is expected to hold; an empty `target` records
  // misses only for that. A find is recorded once a
  // type was seen at nearly one spot (within 0.5 m) in `sightings` calls of seen(): 1 trusts
  // every detection; more keeps a noisy detector's one-off false positives out of memory.
  MemoryRecorder(const HomeMemory* memory, std::string target, double day, int sightings = 1);
  // A detection: attributed to a place of `places` (attribute_place) and recorded as a find.
  void seen(const SceneGraph& places, const std::string& label, const Eigen::Vector3f& position, int parent = -1);
  // A place the robot looked at closely (scene id of `places`).
  void looked_at(const SceneGraph& places, int place);
  // The finds, then the misses, in the order first seen.
  std::vector<MemoryRecord> records() const;
  const std::string& target() const { return target_; }

 private:
  const HomeMemory* memory_;
  std::string target_;
  double day_;
  int sightings_;
  struct Sighting {
    std::string label;
    Eigen::Vector3f position;
    int count = 0;
  };
  std::vector<Sighting> sightings_seen_;  // detections not yet confirmed
  struct Found {
    std::string label, place;
    Eigen::Vector3f position;
  };
  std::vector<Found> found_;
  std::vector<std::string> looked_;  // places, first look order
};

}  // namespace gnnav::runtime
