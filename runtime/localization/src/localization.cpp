#include "gnnav/runtime/localization.h"

#include <ceres/ceres.h>

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <memory>
#include <sstream>

#include "gnnav/common/error.h"

namespace gnnav::runtime {
namespace {

Detection3D failure(std::string reason, int valid_pixels = 0) {
  Detection3D d;
  d.ok = false;
  d.valid_pixels = valid_pixels;
  d.reason_if_not_ok = std::move(reason);
  return d;
}

void check_backproject_arguments(const DepthImage& depth, const CameraIntrinsics& k,
                                 const Eigen::Isometry3d& camera_to_world, const BackprojectOptions& o) {
  if (!(std::isfinite(k.fx) && k.fx > 0 && std::isfinite(k.fy) && k.fy > 0 && std::isfinite(k.cx) &&
        std::isfinite(k.cy)))
    throw Error("backproject: intrinsics must be finite with fx, fy > 0");
  if (depth.metres == nullptr || depth.width <= 0 || depth.height <= 0)
    throw Error("backproject: the depth image is empty or has no data");
  if (k.width != depth.width || k.height != depth.height)
    throw Error("backproject: intrinsics are for " + std::to_string(k.width) + "x" + std::to_string(k.height) +
                " but the depth image is " + std::to_string(depth.width) + "x" + std::to_string(depth.height) +
                " (the depth must be registered to the camera the boxes come from)");
  if (!camera_to_world.matrix().allFinite()) throw Error("backproject: camera_to_world is not finite");
  if (!(o.min_depth_m >= 0 && o.min_depth_m < o.max_depth_m))
    throw Error("backproject: need 0 <= min_depth_m < max_depth_m");
  if (!(o.inner_fraction > 0 && o.inner_fraction <= 1)) throw Error("backproject: inner_fraction must be in (0, 1]");
  if (o.min_valid_pixels < 1) throw Error("backproject: min_valid_pixels must be >= 1");
}

// The centred part of [lo, hi) covering `fraction` of it, at least one pixel.
void inner_range(int lo, int hi, double fraction, int* inner_lo, int* inner_hi) {
  const int n = hi - lo;  // > 0, and no overflow: lo, hi are already clipped to the image
  const int m = std::clamp(static_cast<int>(std::lround(n * fraction)), 1, n);
  *inner_lo = lo + (n - m) / 2;
  *inner_hi = *inner_lo + m;
}

// Median of a non-empty vector (reorders it); the mean of the two middle values when even.
double median(std::vector<double>& v) {
  const std::size_t mid = v.size() / 2;
  std::nth_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid), v.end());
  const double upper = v[mid];
  if (v.size() % 2 == 1) return upper;
  const double lower = *std::max_element(v.begin(), v.begin() + static_cast<std::ptrdiff_t>(mid));
  return 0.5 * (lower + upper);
}

// r = p - x: three residuals, identity Jacobian. Analytic because it is trivial; autodiff
// would only add compile time.
class PointResidual final : public ceres::SizedCostFunction<3, 3> {
 public:
  explicit PointResidual(const Eigen::Vector3d& x) : x_(x) {}
  bool Evaluate(double const* const* parameters, double* residuals, double** jacobians) const override {
    const double* p = parameters[0];
    for (int i = 0; i < 3; ++i) residuals[i] = p[i] - x_[i];
    if (jacobians != nullptr && jacobians[0] != nullptr) {
      Eigen::Map<Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(jacobians[0]).setIdentity();
    }
    return true;
  }

 private:
  Eigen::Vector3d x_;
};

// 1/2 sum_i w_i rho(|p - x_i|^2) over the used observations, Ceres' convention; evaluated
// directly so that the initial cost refers to the same observation set as the last solve.
double cost_of(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& x, const std::vector<double>& w,
               const std::vector<bool>& use, double a) {
  const ceres::HuberLoss huber(a);
  double cost = 0;
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!use[i]) continue;
    double rho[3];
    huber.Evaluate((p - x[i]).squaredNorm(), rho);
    cost += 0.5 * w[i] * rho[0];
  }
  return cost;
}

struct SolveResult {
  int iterations = 0;
  bool converged = false;
  std::string message;
};

SolveResult solve(const std::vector<Eigen::Vector3d>& x, const std::vector<double>& w, const std::vector<bool>& use,
                  const FusionOptions& o, Eigen::Vector3d* p) {
  ceres::Problem problem;  // owns the cost and loss functions (default ownership)
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!use[i]) continue;
    // ScaledLoss puts w_i outside rho, i.e. w_i * rho(s), as the objective says; scaling the
    // residual instead would move the Huber threshold per observation.
    auto* loss = new ceres::ScaledLoss(new ceres::HuberLoss(o.huber_scale_m), w[i], ceres::TAKE_OWNERSHIP);
    problem.AddResidualBlock(new PointResidual(x[i]), loss, p->data());
  }
  ceres::Solver::Options so;
  so.max_num_iterations = o.max_iterations;
  so.linear_solver_type = ceres::DENSE_QR;  // 3 unknowns
  so.num_threads = 1;                       // far too small to gain from threads
  so.logging_type = ceres::SILENT;
  so.minimizer_progress_to_stdout = false;
  ceres::Solver::Summary s;
  ceres::Solve(so, &problem, &s);
  SolveResult r;
  r.iterations = std::max(0, s.num_successful_steps) + std::max(0, s.num_unsuccessful_steps);
  r.converged = s.termination_type == ceres::CONVERGENCE;
  r.message = s.message;
  return r;
}

std::vector<bool> within(const Eigen::Vector3d& p, const std::vector<Eigen::Vector3d>& x, double distance) {
  std::vector<bool> in(x.size());
  for (std::size_t i = 0; i < x.size(); ++i) in[i] = (p - x[i]).norm() <= distance;
  return in;
}

}  // namespace

Detection3D backproject(const PixelBox& box, const DepthImage& depth, const CameraIntrinsics& intrinsics,
                        const Eigen::Isometry3d& camera_to_world, const BackprojectOptions& options) {
  check_backproject_arguments(depth, intrinsics, camera_to_world, options);
  if (box.x_max <= box.x_min || box.y_max <= box.y_min) return failure("empty box");

  // Clip first, so that nothing below can index outside the image whatever the box holds.
  const int x0 = std::max(box.x_min, 0), x1 = std::min(box.x_max, depth.width);
  const int y0 = std::max(box.y_min, 0), y1 = std::min(box.y_max, depth.height);
  if (x1 <= x0 || y1 <= y0) return failure("box outside the image");

  // The inner part of the clipped box: it lies inside the image and inside the visible part
  // of the object, which is where the object's depth is.
  int ix0, ix1, iy0, iy1;
  inner_range(x0, x1, options.inner_fraction, &ix0, &ix1);
  inner_range(y0, y1, options.inner_fraction, &iy0, &iy1);

  std::vector<double> z;
  z.reserve(static_cast<std::size_t>(ix1 - ix0) * static_cast<std::size_t>(iy1 - iy0));
  for (int v = iy0; v < iy1; ++v) {
    const float* row = depth.metres + static_cast<std::size_t>(v) * static_cast<std::size_t>(depth.width);
    for (int u = ix0; u < ix1; ++u) {
      const double d = row[u];
      // NaN fails both comparisons; 0 ("no reading") fails the first unless min_depth_m is 0.
      if (d > 0 && d >= options.min_depth_m && d <= options.max_depth_m) z.push_back(d);
    }
  }
  const int valid = static_cast<int>(z.size());
  if (valid < options.min_valid_pixels)
    return failure("too few valid depth pixels in the inner box (" + std::to_string(valid) + " < " +
                       std::to_string(options.min_valid_pixels) + ")",
                   valid);

  Detection3D d;
  d.depth_m = median(z);
  d.valid_pixels = valid;
  // Centre of the box as given; in doubles, since x_min + x_max may overflow int. With pixel
  // centres at integers, columns x_min .. x_max - 1 have their middle at (x_min + x_max - 1)/2.
  const double u = 0.5 * (static_cast<double>(box.x_min) + static_cast<double>(box.x_max) - 1.0);
  const double v = 0.5 * (static_cast<double>(box.y_min) + static_cast<double>(box.y_max) - 1.0);
  const Eigen::Vector3d p_camera((u - intrinsics.cx) / intrinsics.fx * d.depth_m,
                                 (v - intrinsics.cy) / intrinsics.fy * d.depth_m, d.depth_m);
  d.position_world = camera_to_world * p_camera;
  d.ok = true;
  return d;
}

FusionSummary fuse_observations(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& weights,
                                const FusionOptions& options) {
  if (positions.empty()) throw Error("fuse_observations: no observations");
  if (!weights.empty() && weights.size() != positions.size())
    throw Error("fuse_observations: " + std::to_string(weights.size()) + " weights for " +
                std::to_string(positions.size()) + " observations");
  for (std::size_t i = 0; i < positions.size(); ++i)
    if (!positions[i].allFinite())
      throw Error("fuse_observations: observation " + std::to_string(i) + " is not finite");
  for (std::size_t i = 0; i < weights.size(); ++i)
    if (!(std::isfinite(weights[i]) && weights[i] > 0))
      throw Error("fuse_observations: weight " + std::to_string(i) + " must be finite and > 0");
  if (!(std::isfinite(options.huber_scale_m) && options.huber_scale_m > 0))
    throw Error("fuse_observations: huber_scale_m must be finite and > 0");
  if (options.max_iterations < 1) throw Error("fuse_observations: max_iterations must be >= 1");
  if (!(options.outlier_distance_m > 0)) throw Error("fuse_observations: outlier_distance_m must be > 0");
  if (options.max_refits < 0) throw Error("fuse_observations: max_refits must be >= 0");

  const std::size_t n = positions.size();
  const std::vector<double> w = weights.empty() ? std::vector<double>(n, 1.0) : weights;

  // Component-wise median: up to half the observations can be arbitrarily wrong and the
  // start stays among the inliers.
  Eigen::Vector3d p;
  std::vector<double> c(n);
  for (int k = 0; k < 3; ++k) {
    for (std::size_t i = 0; i < n; ++i) c[i] = positions[i][k];
    p[k] = median(c);
  }

  FusionSummary s;
  s.observations = static_cast<int>(n);
  const Eigen::Vector3d start = p;

  std::vector<bool> use(n, true);
  std::string last_message;
  s.converged = true;
  for (int round = 0;; ++round) {
    const SolveResult r = solve(positions, w, use, options, &p);
    ++s.solves;
    s.iterations += r.iterations;
    s.converged = s.converged && r.converged;
    last_message = r.message;
    if (!options.refit_without_outliers || round >= options.max_refits) break;
    std::vector<bool> in = within(p, positions, options.outlier_distance_m);
    // Stop when nothing changes, or when nothing is an inlier (then no subset is better
    // supported than another and the Huber estimate on all of them is the honest answer).
    if (in == use || std::none_of(in.begin(), in.end(), [](bool b) { return b; })) break;
    use = std::move(in);
  }

  s.position = p;
  const std::vector<bool> in = within(p, positions, options.outlier_distance_m);
  s.inliers = static_cast<int>(std::count(in.begin(), in.end(), true));
  s.initial_cost = cost_of(start, positions, w, use, options.huber_scale_m);
  s.final_cost = cost_of(p, positions, w, use, options.huber_scale_m);

  std::ostringstream report;
  report << "fused " << s.observations << " observations: " << s.inliers << " inliers within "
         << options.outlier_distance_m << " m, " << s.solves << " solve(s), " << s.iterations << " iterations, cost "
         << s.initial_cost << " -> " << s.final_cost << ", " << (s.converged ? "converged" : "NOT converged") << " ("
         << last_message << ")";
  s.report = report.str();
  return s;
}

}  // namespace gnnav::runtime
