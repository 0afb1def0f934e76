#include "gnnav/runtime/room_prior.h"

#include <cmath>
#include <limits>

#include "gnnav/common/error.h"

namespace gnnav::runtime {

void RoomPriorOptions::validate() const {
  if (!std::isfinite(sharpness) || sharpness < 0)
    throw Error("room prior: sharpness must be a finite number >= 0, got " + std::to_string(sharpness));
  if (!std::isfinite(context_weight) || context_weight < 0)
    throw Error("room prior: context_weight must be a finite number >= 0, got " + std::to_string(context_weight));
}

RoomPrior::RoomPrior(const models::WordVectors& vectors, const std::vector<std::string>& vocabulary,
                     RoomPriorOptions options)
    : vectors_(&vectors), options_(options) {
  options_.validate();
  std::vector<float> v;
  for (const std::string& name : vocabulary)
    if (unit_vector(name, v)) vocabulary_.push_back(v);
}

bool RoomPrior::unit_vector(std::string_view name, std::vector<float>& out) const {
  out.assign(static_cast<size_t>(vectors_->dim()), 0.0f);
  if (!vectors_->phrase_vector(name, out.data())) return false;  // the fallback direction says nothing
  double n = 0;
  for (float x : out) n += double(x) * x;
  if (n <= 0) return false;
  const auto inv = static_cast<float>(1.0 / std::sqrt(n));
  for (float& x : out) x *= inv;
  return true;
}

namespace {
double dot(const std::vector<float>& a, const std::vector<float>& b) {
  double s = 0;
  for (size_t k = 0; k < a.size(); ++k) s += double(a[k]) * b[k];
  return s;
}

void normalise(std::vector<float>& v) {
  const double n = std::sqrt(dot(v, v));
  if (n > 0)
    for (float& x : v) x = static_cast<float>(x / n);
}
}  // namespace

bool RoomPrior::room_vector(const MapRoom& room, std::vector<float>& out) const {
  if (!unit_vector(room.name, out)) return false;
  std::vector<float> mean(out.size(), 0.0f), f;
  for (const std::string& name : room.furniture)
    if (unit_vector(name, f))
      for (size_t k = 0; k < f.size(); ++k) mean[k] += f[k];
  normalise(mean);  // stays zero without furniture
  for (size_t k = 0; k < out.size(); ++k) out[k] += static_cast<float>(options_.context_weight) * mean[k];
  normalise(out);
  return true;
}

double RoomPrior::score(std::string_view target, const MapRoom& room) const {
  std::vector<float> t, r;
  if (!unit_vector(target, t) || !room_vector(room, r) || vocabulary_.empty())
    return std::numeric_limits<double>::quiet_NaN();
  double mean = 0;
  for (const auto& c : vocabulary_) mean += dot(c, r);
  return dot(t, r) - mean / static_cast<double>(vocabulary_.size());
}

std::vector<double> RoomPrior::shares(std::string_view target, const std::vector<MapRoom>& rooms) const {
  std::vector<double> s(rooms.size(), 1.0 / static_cast<double>(std::max<size_t>(rooms.size(), 1)));
  std::vector<double> score(rooms.size());
  double top = -std::numeric_limits<double>::infinity();
  for (size_t i = 0; i < rooms.size(); ++i) {
    score[i] = this->score(target, rooms[i]);
    if (std::isnan(score[i])) return s;  // one room unknown: no room is preferred
    top = std::max(top, score[i]);
  }
  double sum = 0;
  for (size_t i = 0; i < rooms.size(); ++i) sum += s[i] = std::exp(options_.sharpness * (score[i] - top));
  for (double& x : s) x /= sum;
  return s;
}

}  // namespace gnnav::runtime
