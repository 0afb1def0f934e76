#pragma once
// Which room of a home the target is in, from the names the map gives its rooms: the part of
// "where is it" that a single room never asks, and in a home the largest (a wrong room costs a
// walk across the corridor and a whole room's looks).
//
// The model ranks furniture by what stands next to what, and Visual Genome's photographs hold
// little of which room a thing belongs in, so the rooms come from the word vectors (GloVe), the
// one zero-shot source that has read about homes. Raw similarity is not the answer: "kitchen"
// is near most household words, so every target would go there first. What counts is how much
// nearer the target is to a room than the model's vocabulary is on average:
//     v_r         = unit(unit(v_name) + λ·unit(mean_f unit(v_f))),  f the room's furniture types,
//     score(t, r) = cos(v_t, v_r) - mean_c cos(v_c, v_r),            c over the model's categories,
//     P(r | t)    = exp(κ·score(t, r)) / Σ_r' exp(κ·score(t, r')),
// v the mean of a name's word vectors (models::WordVectors::phrase_vector), λ the weight of the
// room's furniture (a bedroom is "bedroom" and a bed, a desk, a dresser) and κ the sharpness.
// On homes 1-20 the top room is right for 77% of (home, pickupable type) cases, against 67%
// for raw similarity to the name and 30% by chance (docs/eval.md, "Whole homes"). A room name
// without a word vector leaves the choice uniform (unknown, not guessed), as does a target.
#include <string>
#include <string_view>
#include <vector>

#include "gnnav/models/word_vectors.h"

namespace gnnav::runtime {

struct RoomPriorOptions {
  double sharpness = 50.0;      // κ, chosen on homes 1-20 (docs/eval.md) of 12, 20, 30, 40, 50, 80, 100, 250
  double context_weight = 1.0;  // λ, of 0, 1 and 2 there
  void validate() const;        // throws gnnav::Error: κ and λ finite numbers >= 0
};

// A room as the map has it: its name and the types of the furniture it knows there.
struct MapRoom {
  std::string name;
  std::vector<std::string> furniture;
};

class RoomPrior {
 public:
  // `vectors` must outlive the prior; `vocabulary` is the model's (RuntimeModel::vocabulary()).
  RoomPrior(const models::WordVectors& vectors, const std::vector<std::string>& vocabulary,
            RoomPriorOptions options = {});
  // P(room | target) for each of `rooms` (names as the map gives them, e.g. "kitchen",
  // "living room"), summing to 1. Thread-safe: nothing is cached.
  std::vector<double> shares(std::string_view target, const std::vector<MapRoom>& rooms) const;
  // score(t, r) above; NaN when the target or the room's name has no word vector.
  double score(std::string_view target, const MapRoom& room) const;
  const RoomPriorOptions& options() const { return options_; }

 private:
  bool unit_vector(std::string_view name, std::vector<float>& out) const;
  bool room_vector(const MapRoom& room, std::vector<float>& out) const;
  const models::WordVectors* vectors_;
  RoomPriorOptions options_;
  std::vector<std::vector<float>> vocabulary_;  // unit phrase vectors of the categories that have one
};

}  // namespace gnnav::runtime
