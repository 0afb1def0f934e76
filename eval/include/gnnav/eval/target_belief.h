#pragma once
// COS-POMDP's belief over where the target is, and its factored observation model (Zheng et
// al., zkytony/cos-pomdp), for the Target-POMDP and COS-POMDP baselines.
//
// Belief: a histogram over the target's cell, over the grid's obstacle cells (where objects
// stand: furniture, counters, shelves), uniform at first and updated exactly each step:
//   b'(s_t) ~ b(s_t) * prod_c Pr(z_c | s_t, s_r),
// one factor per class c: the target itself and each correlated class (COS-POMDP only).
// z_c is the class's detection nearest the robot this step, or "none".
//
// Detection model ("fan-far"), for an object of class c at cell s_c, the robot at pose s_r,
// with the class's true- and false-positive rates TP, FP and mean range R; s_c is "in view"
// when it is in the 90-degree field of view with line of sight (any distance up to R + 2 m):
//   w          = 1 if d <= R, exp(-(d - R)^2) beyond
//   z = none   : 1 - TP w if s_c in view, 1 - FP otherwise
//   z = l      : TP w N(l; s_c, 0.5 cell) if s_c in view and l within 1.5 cells of it (taking
//                at least FP / |FOV|), FP / |FOV| otherwise
// |FOV| is the view's area in cells (a quarter disc of radius R). A correlated class
// contributes Pr(z_i | s_t) = sum_{s_i} Pr(z_i | s_i) f(s_i | s_t), f the normalised
// indicator of correlation.h, computed with row prefix sums (a disc or its complement).
#include <string>
#include <vector>

#include "gnnav/eval/correlation.h"
#include "gnnav/runtime/detector_profile.h"
#include "gnnav/sim/search_episode.h"
#include "gnnav/sim/search_world.h"

namespace gnnav::eval {

class TargetBelief {
 public:
  struct Correlated {
    Correlation correlation;
    runtime::DetectorRates detection;
  };
  TargetBelief(const sim::SearchWorld& world, const std::string& target, runtime::DetectorRates target_detection,
               std::vector<Correlated> correlated = {});

  const std::vector<runtime::Cell>& support() const { return support_; }
  const std::vector<double>& probabilities() const { return p_; }
  void update(const sim::Observation& observation);
  // Pr(z | s_t = support cell k) for every k: the product of every factor (update() multiplies
  // the belief by it and normalises; particle filters weight particles by it).
  std::vector<double> likelihood(const sim::Observation& observation) const;
  // Pr(z_c | s_c = support cell k) for every k (exposed for tests).
  std::vector<double> class_likelihood(const std::string& cls, const runtime::DetectorRates& d,
                                       const sim::Observation& observation) const;
  // The probability mass within `radius_m` of a point.
  double mass_within(std::array<double, 2> xz, double radius_m) const;
  int argmax() const;

 private:
  // Per support cell, from one frame's pose: its distance (infinity outside the square of half
  // side `range_m` around the robot, where none is visible), and whether it is in the field of
  // view and in line of sight where it is at most `range_m` away (else false). Every class's
  // in_view(pose, cell, R) with R <= range_m is then distance <= R && visible, found once per
  // frame instead of once per class.
  struct FrameView {
    std::vector<double> distance;
    std::vector<char> visible;
  };
  FrameView frame_view(const runtime::Pose& pose, double range_m) const;
  std::vector<double> class_likelihood(const std::string& cls, const runtime::DetectorRates& d,
                                       const sim::Observation& observation, const FrameView& view) const;
  const sim::SearchWorld& world_;
  std::string target_;
  runtime::DetectorRates target_detection_;
  std::vector<Correlated> correlated_;
  std::vector<runtime::Cell> support_;
  std::vector<int> index_of_;           // grid cell -> support index or -1
  std::vector<double> support_prefix_;  // per row, prefix sums of "is a support cell" (width + 1 per row)
  std::vector<double> p_;
};

}  // namespace gnnav::eval
