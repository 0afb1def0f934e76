#include "gnnav/eval/target_belief.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <numeric>

namespace gnnav::eval {
namespace {
constexpr double kSigmaCells = 0.5, kNearCells = 1.5, kTail_m = 2.0;
// Per row offset dr in [-rr, rr], rr = ceil(mu / res): the largest m with (m res)^2 + (dr res)^2
// < mu^2, the half-width in cells of the open disc of radius mu on that row (-1: none).
std::vector<int> disc_half_widths(double mu, double res) {
  const int rr = static_cast<int>(std::ceil(mu / res));
  std::vector<int> half(static_cast<size_t>(2 * rr + 1), -1);
  for (int dr = -rr; dr <= rr; ++dr) {
    const double dy = dr * res, rem = mu * mu - dy * dy;
    if (rem <= 0) continue;
    int m = static_cast<int>(std::floor(std::sqrt(rem) / res));
    while (m >= 0 && (m * res) * (m * res) + dy * dy >= mu * mu) --m;
    half[static_cast<size_t>(dr + rr)] = m;
  }
  return half;
}

}  // namespace

TargetBelief::TargetBelief(const sim::SearchWorld& world, const std::string& target, runtime::DetectorRates td,
                           std::vector<Correlated> correlated)
    : world_(world), target_(target), target_detection_(td), correlated_(std::move(correlated)) {
  const auto& g = world.grid();
  index_of_.assign(static_cast<size_t>(g.width()) * static_cast<size_t>(g.height()), -1);
  // Where an object can be: any cell the robot cannot stand on, but a home's walls.
  const auto& walls = world.walls();
  for (int r = 0; r < g.height(); ++r)
    for (int c = 0; c < g.width(); ++c)
      if (!g.free({c, r}) &&
          (walls.empty() || !walls[static_cast<size_t>(r) * static_cast<size_t>(g.width()) + static_cast<size_t>(c)])) {
        index_of_[static_cast<size_t>(r) * static_cast<size_t>(g.width()) + static_cast<size_t>(c)] =
            static_cast<int>(support_.size());
        support_.push_back({c, r});
      }
  p_.assign(support_.size(), support_.empty() ? 0.0 : 1.0 / static_cast<double>(support_.size()));
  // Row prefix sums of the support indicator, for the correlated classes' disc means.
  support_prefix_.assign(static_cast<size_t>(g.width() + 1) * static_cast<size_t>(g.height()), 0.0);
  for (int r = 0; r < g.height(); ++r) {
    const size_t base = static_cast<size_t>(r) * static_cast<size_t>(g.width() + 1);
    for (int c = 0; c < g.width(); ++c)
      support_prefix_[base + static_cast<size_t>(c) + 1] =
          support_prefix_[base + static_cast<size_t>(c)] +
          (index_of_[static_cast<size_t>(r) * static_cast<size_t>(g.width()) + static_cast<size_t>(c)] >= 0 ? 1.0
                                                                                                            : 0.0);
  }
}

TargetBelief::FrameView TargetBelief::frame_view(const runtime::Pose& pose, double range_m) const {
  FrameView v;
  v.distance.resize(support_.size());
  v.visible.resize(support_.size());
  const auto robot = world_.grid().cell_center(pose.cell);
  for (size_t k = 0; k < support_.size(); ++k) {
    const auto c = world_.grid().cell_center(support_[k]);
    // Outside the square around the range a cell is out of it (ViewGeometry::in_view): no
    // distance is needed there, and most of a home's cells are.
    if (std::abs(c[0] - robot[0]) > range_m || std::abs(c[1] - robot[1]) > range_m) {
      v.distance[k] = std::numeric_limits<double>::infinity();
      v.visible[k] = 0;
      continue;
    }
    v.distance[k] = world_.distance(pose, c);
    v.visible[k] = v.distance[k] <= range_m && world_.in_view(pose, c, range_m);
  }
  return v;
}

std::vector<double> TargetBelief::class_likelihood(const std::string& cls, const runtime::DetectorRates& d,
                                                   const sim::Observation& obs) const {
  return class_likelihood(cls, d, obs, frame_view(obs.pose, d.range_m + kTail_m));
}

std::vector<double> TargetBelief::class_likelihood(const std::string& cls, const runtime::DetectorRates& d,
                                                   const sim::Observation& obs, const FrameView& view) const {
  const auto& g = world_.grid();
  const double res = g.resolution();
  // z_c: the class's detection nearest the robot, if any.
  const sim::SeenObject* z = nullptr;
  for (const auto& s : obs.detections)
    if (s.type == cls && (!z || world_.distance(obs.pose, s.xz) < world_.distance(obs.pose, z->xz))) z = &s;
  const double fov_cells = std::max(1.0, std::numbers::pi * d.range_m * d.range_m / 4 / (res * res));
  const double fp_density = d.false_positive / fov_cells;
  std::vector<double> out(support_.size());
  for (size_t k = 0; k < support_.size(); ++k) {
    const auto c = g.cell_center(support_[k]);
    const double dist = view.distance[k];
    const bool in_view = view.visible[k] && dist <= d.range_m + kTail_m;
    double w = 0;
    if (in_view) w = dist <= d.range_m ? 1.0 : std::exp(-(dist - d.range_m) * (dist - d.range_m));
    if (!z) {
      out[k] = in_view ? 1 - d.true_positive * w : 1 - d.false_positive;
      continue;
    }
    if (!in_view) {
      out[k] = fp_density;
      continue;
    }
    const double r_cells = std::hypot(z->xz[0] - c[0], z->xz[1] - c[1]) / res;
    if (r_cells <= kNearCells) {
      const double n = std::exp(-r_cells * r_cells / (2 * kSigmaCells * kSigmaCells)) /
                       (2 * std::numbers::pi * kSigmaCells * kSigmaCells);
      out[k] = std::max(d.true_positive * w * n, fp_density);
    } else {
      out[k] = fp_density;
    }
  }
  return out;
}

void TargetBelief::update(const sim::Observation& obs) {
  if (support_.empty()) return;
  const std::vector<double> l = likelihood(obs);
  for (size_t k = 0; k < p_.size(); ++k) p_[k] *= l[k];
  const double sum = std::accumulate(p_.begin(), p_.end(), 0.0);
  if (sum > 0 && std::isfinite(sum)) {
    for (double& v : p_) v /= sum;
  } else {
    std::fill(p_.begin(), p_.end(), 1.0 / static_cast<double>(p_.size()));  // every cell ruled out: start over
  }
}

std::vector<double> TargetBelief::likelihood(const sim::Observation& obs) const {
  const auto& g = world_.grid();
  double reach = target_detection_.range_m;
  for (const auto& cor : correlated_) reach = std::max(reach, cor.detection.range_m);
  const FrameView view = frame_view(obs.pose, reach + kTail_m);
  std::vector<double> out = class_likelihood(target_, target_detection_, obs, view);
  if (support_.empty()) return out;
  // Correlated classes: Pr(z_i | s_t) = mean of Pr(z_i | s_i) over the cells s_i related to
  // s_t (a disc of radius mu, or its complement), by row prefix sums of the likelihood and of
  // the support indicator.
  const int w = g.width(), h = g.height();
  std::vector<double> pl(static_cast<size_t>(w + 1) * static_cast<size_t>(h));
  for (const auto& cor : correlated_) {
    const std::vector<double> li = class_likelihood(cor.correlation.cls, cor.detection, obs, view);
    double total_l = 0;
    for (double v : li) total_l += v;
    const double total_c = static_cast<double>(support_.size());
    for (int r = 0; r < h; ++r) {
      const size_t base = static_cast<size_t>(r) * static_cast<size_t>(w + 1);
      pl[base] = 0;
      for (int c = 0; c < w; ++c) {
        const int k = index_of_[static_cast<size_t>(r) * static_cast<size_t>(w) + static_cast<size_t>(c)];
        pl[base + static_cast<size_t>(c) + 1] =
            pl[base + static_cast<size_t>(c)] + (k >= 0 ? li[static_cast<size_t>(k)] : 0.0);
      }
    }
    const std::vector<int> half = disc_half_widths(cor.correlation.mean_m, g.resolution());
    const int rr = static_cast<int>(half.size() / 2);
    for (size_t k = 0; k < support_.size(); ++k) {
      const runtime::Cell t = support_[k];
      double sl = 0, sc = 0;  // over the open disc dist < mu
      for (int dr = -rr; dr <= rr; ++dr) {
        const int r = t.row + dr, m = half[static_cast<size_t>(dr + rr)];
        if (r < 0 || r >= h || m < 0) continue;
        const int c0 = std::max(0, t.col - m), c1 = std::min(w - 1, t.col + m);
        const size_t base = static_cast<size_t>(r) * static_cast<size_t>(w + 1);
        sl += pl[base + static_cast<size_t>(c1) + 1] - pl[base + static_cast<size_t>(c0)];
        sc += support_prefix_[base + static_cast<size_t>(c1) + 1] - support_prefix_[base + static_cast<size_t>(c0)];
      }
      if (!cor.correlation.close()) sl = total_l - sl, sc = total_c - sc;
      out[k] *= sc > 0 ? sl / sc : total_l / total_c;
    }
  }
  return out;
}

double TargetBelief::mass_within(std::array<double, 2> xz, double radius_m) const {
  double m = 0;
  for (size_t k = 0; k < support_.size(); ++k) {
    const auto c = world_.grid().cell_center(support_[k]);
    if (std::hypot(c[0] - xz[0], c[1] - xz[1]) <= radius_m) m += p_[k];
  }
  return m;
}

int TargetBelief::argmax() const { return static_cast<int>(std::max_element(p_.begin(), p_.end()) - p_.begin()); }

}  // namespace gnnav::eval
