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
}

const std::vector<Ranked>& ModelPrior::rank() {
  if (!update_ && !first_.empty()) return first_;
  const std::vector<Ranked>& r = session_->rank_candidates();
  if (update_) return r;
  first_ = r;
  return first_;
}

void ModelPrior::observe(const std::vector<Detection>& detections) {
  if (update_ && !detections.empty()) session_->observe(detections);
}

FixedPrior::FixedPrior(std::vector<double> scores, std::vector<int> tie_order) {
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
  // A floor of 1% of the best score: an area the table knows nothing of is unlikely, not impossible.
  std::vector<double> floored(n);
  for (size_t i = 0; i < n; ++i) floored[i] = top > 0 ? std::max(scores[i], 0.01 * top) : 1.0, sum += floored[i];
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

}  // namespace gnnav::runtime
