#include "gnnav/runtime/area_prior.h"

#include <algorithm>
#include <numeric>

#include "gnnav/common/error.h"

namespace gnnav::runtime {

SceneGraph known_scene(const std::vector<KnownObject>& known) {
  SceneGraph g;
  for (const KnownObject& k : known) {
    SceneObject o;
    o.label = k.label;
    o.category = k.category;
    o.position = k.position;
    o.box = k.box;
    o.stationary = true;
    o.parent = k.parent;
    o.key = k.key;
    g.add(std::move(o));
  }
  return g;
}

ModelPrior::ModelPrior(const RuntimeModel& model, const std::vector<KnownObject>& known, int32_t target, bool update)
    : update_(update) {
  SearchOptions so;
  so.max_steps = 1 << 30;  // the searcher owns the budget; the session only ranks
  session_.emplace(model, known_scene(known), target, so);
  for (const KnownObject& k : known) {
    known_at_.push_back(k.position);
    room_names_.push_back(k.room);
    labels_.push_back(k.label);
  }
}

void ModelPrior::use_rooms(const RoomPrior& rooms, std::string_view target_label) {
  std::vector<MapRoom> map;  // each room once, with each furniture type once
  room_of_.clear();
  for (size_t k = 0; k < room_names_.size(); ++k) {
    auto it = std::find_if(map.begin(), map.end(), [&](const MapRoom& r) { return r.name == room_names_[k]; });
    room_of_.push_back(static_cast<int>(it - map.begin()));
    if (it == map.end()) it = map.insert(map.end(), MapRoom{room_names_[k], {}});
    if (std::find(it->furniture.begin(), it->furniture.end(), labels_[k]) == it->furniture.end())
      it->furniture.push_back(labels_[k]);
  }
  const bool named = std::none_of(map.begin(), map.end(), [](const MapRoom& r) { return r.name.empty(); });
  room_share_ = map.size() > 1 && named ? rooms.shares(target_label, map) : std::vector<double>{};
}

const std::vector<Ranked>& ModelPrior::rank() {
  if (!update_ && !first_.empty()) return weigh_rooms(first_);
  const std::vector<Ranked>& r = session_->rank_candidates();
  if (update_) return weigh_rooms(r);
  first_ = r;
  return weigh_rooms(first_);
}

void ModelPrior::observe(const std::vector<Detection>& detections) {
  for (const Detection& d : detections) {  // each takes the next scene id, and the nearest known object's room
    if (room_share_.empty()) break;
    size_t best = 0;
    for (size_t k = 1; k < known_at_.size(); ++k)
      if ((known_at_[k] - d.position).squaredNorm() < (known_at_[best] - d.position).squaredNorm()) best = k;
    room_of_.push_back(room_of_[best]);
  }
  if (update_ && !detections.empty()) session_->observe(detections);
}

const std::vector<Ranked>& ModelPrior::weigh_rooms(const std::vector<Ranked>& ranking) {
  if (room_share_.empty()) return ranking;
  std::vector<double> in_room(room_share_.size(), 0.0);
  for (const Ranked& r : ranking) in_room[static_cast<size_t>(room_of_[static_cast<size_t>(r.object)])] += r.share;
  weighed_ = ranking;
  for (Ranked& r : weighed_) {
    const auto room = static_cast<size_t>(room_of_[static_cast<size_t>(r.object)]);
    r.share = in_room[room] > 0 ? room_share_[room] * r.share / in_room[room] : 0.0;
  }
  std::stable_sort(weighed_.begin(), weighed_.end(),
                   [](const Ranked& a, const Ranked& b) { return a.share > b.share; });
  return weighed_;
}

FixedPrior::FixedPrior(std::vector<double> scores, std::vector<int> tie_order, double floor) {
  const size_t n = scores.size();
  if (tie_order.empty()) {
    tie_order.resize(n);
    std::iota(tie_order.begin(), tie_order.end(), 0);
  }
  if (tie_order.size() != n) throw Error("fixed prior: the tie order has another length than the scores");
  std::vector<int> place(n);
  for (size_t i = 0; i < n; ++i) place.at(static_cast<size_t>(tie_order[i])) = static_cast<int>(i);
  double top = 0, sum = 0;
  for (double s : scores) {
    if (!(s >= 0)) throw Error("fixed prior: a score is negative or not a number");
    top = std::max(top, s);
  }
  if (!(floor >= 0 && floor <= 1)) throw Error("fixed prior: the floor must lie in [0, 1]");
  std::vector<double> floored(n);
  for (size_t i = 0; i < n; ++i) floored[i] = top > 0 ? std::max(scores[i], floor * top) : 1.0, sum += floored[i];
  for (size_t i = 0; i < n; ++i) {
    Ranked r;
    r.object = static_cast<int>(i);
    r.share = floored[i] / sum;
    r.probability = r.share;
    ranking_.push_back(std::move(r));
  }
  // Ranked by the scores themselves (below the floor too), ties in the tie order.
  std::sort(ranking_.begin(), ranking_.end(), [&](const Ranked& a, const Ranked& b) {
    const double sa = scores[static_cast<size_t>(a.object)], sb = scores[static_cast<size_t>(b.object)];
    if (sa != sb) return sa > sb;
    return place[static_cast<size_t>(a.object)] < place[static_cast<size_t>(b.object)];
  });
}

std::vector<Ranked> rank_receptacles(const RuntimeModel& model, const std::vector<KnownObject>& receptacles,
                                     int32_t target_category, const RoomPrior* rooms, std::string_view target_label) {
  if (receptacles.empty()) return {};
  ModelPrior prior(model, receptacles, target_category, /*update=*/false);
  if (rooms) prior.use_rooms(*rooms, target_label);
  return prior.rank();
}

}  // namespace gnnav::runtime
