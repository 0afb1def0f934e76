#include "gnnav/eval/greedy_nbv_agent.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <limits>
#include <map>
#include <numbers>
#include <set>

#include "gnnav/common/error.h"

namespace gnnav::eval {
namespace {

constexpr int kParticles = 100, kViewpoints = 10, kMinUnique = 20;
constexpr double kAlpha = 0.1, kBeta = 0.4, kSigma = 0.5, kDoneWeight = 0.2, kDoneCells = 3.2, kFacingDeg = 15;

}  // namespace

GreedyNbvAgent::GreedyNbvAgent(const sim::SearchWorld& world, const std::string& target, runtime::DetectorRates td,
                               std::vector<TargetBelief::Correlated> correlated, uint64_t seed,
                               std::vector<double> prior)
    : world_(world),
      target_(target),
      detection_(td),
      correlated_(correlated),
      model_(world, target, td, correlated),
      rng_(seed),
      cells_apart_(world.grid()) {
  const int n = static_cast<int>(model_.support().size());
  if (n == 0) return;
  if (!prior.empty() && prior.size() != static_cast<size_t>(n))
    throw Error("Greedy-NBV: the prior must have one weight per support cell");
  std::vector<double> cdf;
  for (double w : prior) cdf.push_back((cdf.empty() ? 0.0 : cdf.back()) + w);
  for (int i = 0; i < kParticles; ++i) {
    int cell = static_cast<int>(rng_.below(static_cast<uint64_t>(n)));
    if (!cdf.empty() && cdf.back() > 0)
      cell = std::min(
          n - 1,
          static_cast<int>(std::upper_bound(cdf.begin(), cdf.end(), rng_.uniform_double() * cdf.back()) - cdf.begin()));
    target_particles_.cell.push_back(cell);
    target_particles_.weight.push_back(1.0 / kParticles);
  }
  // Each correlated class: a target particle, then a cell related to it (uniform over f).
  const auto& support = model_.support();
  for (const auto& c : correlated_) {
    Particles ps;
    for (int i = 0; i < kParticles; ++i) {
      const int t = target_particles_.cell[static_cast<size_t>(rng_.below(kParticles))];
      int s = t;
      for (int tries = 0; tries < 50; ++tries) {
        const int cand = static_cast<int>(rng_.below(static_cast<uint64_t>(n)));
        if (c.correlation.related(cells_apart_(support[static_cast<size_t>(cand)], support[static_cast<size_t>(t)]) *
                                  world.grid().resolution())) {
          s = cand;
          break;
        }
      }
      ps.cell.push_back(s);
      ps.weight.push_back(1.0 / kParticles);
    }
    correlated_particles_.push_back(std::move(ps));
  }
}

void GreedyNbvAgent::reweight(Particles& ps, const std::vector<double>& l) {
  double sum = 0;
  for (size_t i = 0; i < ps.cell.size(); ++i) sum += (ps.weight[i] *= l[static_cast<size_t>(ps.cell[i])]);
  const size_t n = ps.cell.size();
  if (!(sum > 0) || !std::isfinite(sum)) {
    std::fill(ps.weight.begin(), ps.weight.end(), 1.0 / static_cast<double>(n));
    return;
  }
  double ess_inv = 0;
  for (double& w : ps.weight) w /= sum, ess_inv += w * w;
  if (1.0 / ess_inv >= static_cast<double>(n) / 2) return;
  // Systematic resampling, then reinvigoration when few distinct cells remain: copies move to
  // a random neighbouring obstacle cell (the support), as the published filter shifts by 0/1.
  Particles out;
  const double step = 1.0 / static_cast<double>(n);
  double u = rng_.uniform_double() * step, c = ps.weight[0];
  size_t j = 0;
  for (size_t i = 0; i < n; ++i, u += step) {
    while (u > c && j + 1 < n) c += ps.weight[++j];
    out.cell.push_back(ps.cell[j]);
    out.weight.push_back(step);
  }
  std::set<int> unique(out.cell.begin(), out.cell.end());
  if (static_cast<int>(unique.size()) <= kMinUnique) {
    const auto& support = model_.support();
    for (size_t i = 0; i < n; ++i) {
      const runtime::Cell at = support[static_cast<size_t>(out.cell[i])];
      const runtime::Cell to{at.col + static_cast<int>(rng_.below(3)) - 1,
                             at.row + static_cast<int>(rng_.below(3)) - 1};
      for (size_t k = 0; k < support.size(); ++k)
        if (support[k] == to) {
          out.cell[i] = static_cast<int>(k);
          break;
        }
    }
  }
  ps = std::move(out);
}

void GreedyNbvAgent::choose_goal(const runtime::Pose& pose) {
  plan_.clear();
  next_ = 0;
  const auto best = best_viewpoint(pose);
  if (!best) return;
  const auto plan = runtime::GridPlanner(world_.grid()).plan(pose, std::vector<runtime::Pose>{*best});
  if (plan.found()) plan_ = plan.actions;
}

std::optional<runtime::Pose> GreedyNbvAgent::best_viewpoint(const runtime::Pose& pose) {
  const auto& g = world_.grid();
  const auto& support = model_.support();
  if (support.empty()) return std::nullopt;
  // Path lengths (cells) from the robot to every cell, for nav_dist.
  std::vector<int> dist(static_cast<size_t>(g.width()) * static_cast<size_t>(g.height()), -1);
  std::deque<runtime::Cell> q{pose.cell};
  dist[static_cast<size_t>(pose.cell.row) * static_cast<size_t>(g.width()) + static_cast<size_t>(pose.cell.col)] = 0;
  std::vector<runtime::Cell> reachable;
  while (!q.empty()) {
    const runtime::Cell c = q.front();
    q.pop_front();
    reachable.push_back(c);
    for (int k = 0; k < runtime::kNumHeadings; ++k) {
      const runtime::Cell n = world_.step({c, k}, runtime::Action::kMoveAhead).cell;
      int& dn = dist[static_cast<size_t>(n.row) * static_cast<size_t>(g.width()) + static_cast<size_t>(n.col)];
      if (dn >= 0) continue;
      dn = dist[static_cast<size_t>(c.row) * static_cast<size_t>(g.width()) + static_cast<size_t>(c.col)] + 1;
      q.push_back(n);
    }
  }
  double best_score = -std::numeric_limits<double>::infinity();
  std::optional<runtime::Pose> best;
  std::vector<double> cdf;
  double acc = 0;
  for (double w : target_particles_.weight) cdf.push_back(acc += w);
  std::map<int, double> mass;  // the condensed belief: weight per support cell
  for (size_t i = 0; i < target_particles_.cell.size(); ++i)
    mass[target_particles_.cell[i]] += target_particles_.weight[i];
  for (int v = 0; v < kViewpoints; ++v) {
    const size_t pi =
        static_cast<size_t>(std::lower_bound(cdf.begin(), cdf.end(), rng_.uniform_double() * acc) - cdf.begin());
    const size_t pidx = std::min(pi, target_particles_.cell.size() - 1);
    const runtime::Cell t = support[static_cast<size_t>(target_particles_.cell[pidx])];
    runtime::Cell vc = reachable.front();
    for (const auto& c : reachable)
      if (cells_apart_(c, t) < cells_apart_(vc, t)) vc = c;
    const runtime::Pose vp{vc, runtime::heading_towards(g.cell_center(vc), g.cell_center(t))};
    const int nav =
        std::max(1, dist[static_cast<size_t>(vc.row) * static_cast<size_t>(g.width()) + static_cast<size_t>(vc.col)]);
    double corr_term = 0;
    for (size_t i = 0; i < correlated_.size(); ++i) {
      double seen = 0;
      const auto& ps = correlated_particles_[i];
      for (size_t j = 0; j < ps.cell.size(); ++j) {
        const runtime::Cell s = support[static_cast<size_t>(ps.cell[j])];
        if (!correlated_[i].correlation.related(cells_apart_(s, t) * g.resolution())) continue;
        if (world_.in_view(vp, g.cell_center(s), correlated_[i].detection.range_m)) seen += ps.weight[j];
      }
      corr_term = std::max(corr_term, seen);
    }
    const double w_target = mass[target_particles_.cell[pidx]] / acc;
    const double score = w_target + kAlpha / (kSigma * std::atan(static_cast<double>(nav))) + kBeta * corr_term;
    if (score > best_score) best_score = score, best = vp;  // the best, not the last
  }
  return best;
}

std::optional<runtime::Action> GreedyNbvAgent::act(const sim::Observation& obs) {
  const auto& support = model_.support();
  if (support.empty()) return runtime::Action::kRotateLeft;
  reweight(target_particles_, model_.likelihood(obs));
  for (size_t i = 0; i < correlated_.size(); ++i)
    reweight(correlated_particles_[i],
             model_.class_likelihood(correlated_[i].correlation.cls, correlated_[i].detection, obs));
  // Done: the most likely cell's weight, its distance and the robot's facing.
  std::map<int, double> mass;
  for (size_t i = 0; i < target_particles_.cell.size(); ++i)
    mass[target_particles_.cell[i]] += target_particles_.weight[i];
  const auto mpe =
      std::max_element(mass.begin(), mass.end(), [](const auto& a, const auto& b) { return a.second < b.second; });
  const auto& g = world_.grid();
  const runtime::Cell t = support[static_cast<size_t>(mpe->first)];
  if (mpe->second > kDoneWeight && cells_apart_(obs.pose.cell, t) <= kDoneCells) {
    const auto c = g.cell_center(obs.pose.cell), tc = g.cell_center(t);
    double diff = std::atan2(tc[1] - c[1], tc[0] - c[0]) - obs.pose.heading * std::numbers::pi / 4;
    while (diff > std::numbers::pi) diff -= 2 * std::numbers::pi;
    while (diff < -std::numbers::pi) diff += 2 * std::numbers::pi;
    if (std::abs(diff) <= kFacingDeg * std::numbers::pi / 180 || obs.pose.cell == t) return std::nullopt;
  }
  if (next_ >= plan_.size()) choose_goal(obs.pose);
  if (next_ < plan_.size()) return plan_[next_++];
  return runtime::Action::kRotateLeft;
}

}  // namespace gnnav::eval
