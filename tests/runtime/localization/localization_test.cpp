// Localisation tests on a synthetic scene whose truth is known: a camera with known
// intrinsics and pose looks at a flat wall at 2.0 m; a box-shaped object whose front face is
// at 1.5 m is rendered by ray casting (so its side faces show up at depths between 1.5 m and
// its back, as on a real sensor), with depth noise, holes and flying pixels added.
#include "gnnav/runtime/localization.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <climits>
#include <cmath>
#include <cstdio>
#include <limits>
#include <numbers>
#include <vector>

#include "gnnav/common/error.h"
#include "gnnav/common/random.h"

namespace gnnav::runtime {
namespace {

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

double gaussian(Rng& rng, double sigma) {        // Box-Muller; the same stream on every platform
  const double u1 = 1.0 - rng.uniform_double();  // (0, 1], log() is finite
  const double u2 = rng.uniform_double();
  return sigma * std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * std::numbers::pi * u2);
}

// An axis-aligned box in the camera frame.
struct Cuboid {
  Eigen::Vector3d lo, hi;
  Eigen::Vector3d front_centre() const { return {0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), lo.z()}; }
};

struct Scene {
  CameraIntrinsics k{525.0, 525.0, 319.5, 239.5, 640, 480};
  Eigen::Isometry3d camera_to_world = Eigen::Isometry3d::Identity();
  std::vector<float> depth;
  PixelBox object_pixels{INT_MAX, INT_MAX, INT_MIN, INT_MIN};  // tight box of the hit pixels

  Scene() {
    camera_to_world.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 1.0, 0.1).normalized()).toRotationMatrix();
    camera_to_world.translation() = Eigen::Vector3d(1.0, -2.0, 0.8);
    depth.assign(static_cast<size_t>(k.width * k.height), 2.0f);
  }
  DepthImage image() const { return {k.width, k.height, depth.data()}; }

  // Ray casting with the slab method; the ray through pixel (u, v) is t * (xn, yn, 1), so the
  // entry parameter t is the z-depth.
  void render(const Cuboid& c, double wall_z = 2.0) {
    for (int v = 0; v < k.height; ++v) {
      for (int u = 0; u < k.width; ++u) {
        const Eigen::Vector3d d((u - k.cx) / k.fx, (v - k.cy) / k.fy, 1.0);
        double t_in = 0, t_out = std::numeric_limits<double>::infinity();
        for (int a = 0; a < 3; ++a) {
          double t0 = c.lo[a] / d[a], t1 = c.hi[a] / d[a];
          if (t0 > t1) std::swap(t0, t1);
          t_in = std::max(t_in, t0);
          t_out = std::min(t_out, t1);
        }
        float& z = depth[static_cast<size_t>(v * k.width + u)];
        if (t_in <= t_out && t_in < wall_z) {
          z = static_cast<float>(t_in);
          object_pixels.x_min = std::min(object_pixels.x_min, u);
          object_pixels.y_min = std::min(object_pixels.y_min, v);
          object_pixels.x_max = std::max(object_pixels.x_max, u + 1);
          object_pixels.y_max = std::max(object_pixels.y_max, v + 1);
        } else {
          z = static_cast<float>(wall_z);
        }
      }
    }
  }

  // What a real sensor adds: 3 mm noise, 10 % holes (NaN), 3 % zeros, 5 % flying pixels.
  void corrupt(uint64_t seed) {
    Rng rng(seed);
    for (float& z : depth) {
      const double r = rng.uniform_double();
      if (r < 0.10)
        z = kNaN;
      else if (r < 0.13)
        z = 0.0f;
      else if (r < 0.18)
        z = static_cast<float>(0.3 + 4.7 * rng.uniform_double());
      else
        z += static_cast<float>(gaussian(rng, 0.003));
    }
  }

  // The box a detector that predicts the full extent would give, from the projected corners,
  // even where it leaves the image. Pixel u is covered if its centre lies in [u_min, u_max].
  PixelBox projected_box(const Cuboid& c) const {
    double u_lo = 1e300, u_hi = -1e300, v_lo = 1e300, v_hi = -1e300;
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d p((i & 1) ? c.hi.x() : c.lo.x(), (i & 2) ? c.hi.y() : c.lo.y(),
                              (i & 4) ? c.hi.z() : c.lo.z());
      const double u = k.fx * p.x() / p.z() + k.cx, v = k.fy * p.y() / p.z() + k.cy;
      u_lo = std::min(u_lo, u), u_hi = std::max(u_hi, u);
      v_lo = std::min(v_lo, v), v_hi = std::max(v_hi, v);
    }
    return {static_cast<int>(std::ceil(u_lo)), static_cast<int>(std::ceil(v_lo)),
            static_cast<int>(std::floor(u_hi)) + 1, static_cast<int>(std::floor(v_hi)) + 1};
  }
};

// 30 cm x 20 cm x 30 cm deep, front face at 1.5 m, right of and above the optical axis.
const Cuboid kObject{{0.05, -0.2, 1.5}, {0.35, 0.0, 1.8}};

TEST(Backproject, RecoversTheObjectCentreInACleanScene) {
  Scene s;
  s.render(kObject);
  EXPECT_EQ(s.object_pixels.x_min, s.projected_box(kObject).x_min);  // the scene is consistent
  const Detection3D d = backproject(s.object_pixels, s.image(), s.k, s.camera_to_world);
  ASSERT_TRUE(d.ok) << d.reason_if_not_ok;
  const Eigen::Vector3d truth = s.camera_to_world * kObject.front_centre();
  const double error = (d.position_world - truth).norm();
  std::printf("[ measured ] clean scene: error %.4f m, depth %.4f m, %d valid pixels\n", error, d.depth_m,
              d.valid_pixels);
  EXPECT_LT(error, 0.02);
  EXPECT_NEAR(d.depth_m, 1.5, 1e-6);
  EXPECT_TRUE(d.reason_if_not_ok.empty());
}

TEST(Backproject, IsRobustToNoiseHolesAndFlyingPixels) {
  Scene s;
  s.render(kObject);
  s.corrupt(42);
  const Detection3D d = backproject(s.object_pixels, s.image(), s.k, s.camera_to_world);
  ASSERT_TRUE(d.ok) << d.reason_if_not_ok;
  const double error = (d.position_world - s.camera_to_world * kObject.front_centre()).norm();
  std::printf("[ measured ] noisy scene: error %.4f m, depth %.4f m, %d valid pixels\n", error, d.depth_m,
              d.valid_pixels);
  EXPECT_LT(error, 0.02);
}

TEST(Backproject, TheInnerBoxIsWhatKeepsTheBackgroundOut) {
  // A box twice the object's size is half background: its full-box median is the wall,
  // its inner half is the object.
  Scene s;
  s.render(kObject);
  const PixelBox b = s.object_pixels;
  const int w = b.x_max - b.x_min, h = b.y_max - b.y_min;
  const PixelBox loose{b.x_min - w / 2, b.y_min - h / 2, b.x_max + w / 2, b.y_max + h / 2};
  BackprojectOptions whole;
  whole.inner_fraction = 1.0;
  EXPECT_NEAR(backproject(loose, s.image(), s.k, s.camera_to_world, whole).depth_m, 2.0, 1e-6);
  EXPECT_NEAR(backproject(loose, s.image(), s.k, s.camera_to_world).depth_m, 1.5, 1e-6);
}

TEST(Backproject, ABoxPartlyOutsideTheImageUsesTheVisiblePart) {
  // A 3 cm thick panel straddles the right image border (x = 0.914 m at 1.5 m). Thin,
  // because a deep object this far off axis shows a side face that moves the silhouette's
  // centre (see the header); that is a different effect from the clipping tested here.
  const Cuboid truncated{{0.75, -0.1, 1.5}, {1.05, 0.1, 1.53}};
  Scene s;
  s.render(truncated);
  s.corrupt(7);
  const PixelBox box = s.projected_box(truncated);
  ASSERT_GT(box.x_max, s.k.width);
  const Detection3D d = backproject(box, s.image(), s.k, s.camera_to_world);
  ASSERT_TRUE(d.ok) << d.reason_if_not_ok;
  const double error = (d.position_world - s.camera_to_world * truncated.front_centre()).norm();
  std::printf("[ measured ] box partly outside the image: error %.4f m\n", error);
  EXPECT_LT(error, 0.02);

  // The same box as a clipping detector would report it has its centre too far left.
  const PixelBox clipped{box.x_min, box.y_min, s.k.width, box.y_max};
  const Detection3D c = backproject(clipped, s.image(), s.k, s.camera_to_world);
  ASSERT_TRUE(c.ok);
  const double clipped_error = (c.position_world - s.camera_to_world * truncated.front_centre()).norm();
  std::printf("[ measured ] same box clipped by the detector: error %.4f m\n", clipped_error);
  EXPECT_GT(clipped_error, error);

  // Boxes from far beyond int range on every side: clipped to the image, no overflow.
  const Detection3D all = backproject({INT_MIN, INT_MIN, INT_MAX, INT_MAX}, s.image(), s.k, s.camera_to_world);
  EXPECT_TRUE(all.ok) << all.reason_if_not_ok;
}

TEST(Backproject, BoxesOutsideTheImageOrEmptyAreNotOk) {
  Scene s;
  s.render(kObject);
  for (const PixelBox& b : {PixelBox{640, 100, 700, 200}, PixelBox{-50, 10, 0, 50}, PixelBox{10, 480, 50, 600},
                            PixelBox{-300, -300, -100, -100}, PixelBox{INT_MIN, INT_MIN, INT_MIN + 5, INT_MIN + 5}}) {
    const Detection3D d = backproject(b, s.image(), s.k, s.camera_to_world);
    EXPECT_FALSE(d.ok);
    EXPECT_EQ(d.reason_if_not_ok, "box outside the image");
  }
  for (const PixelBox& b : {PixelBox{10, 10, 10, 20}, PixelBox{10, 10, 20, 5}}) {
    const Detection3D d = backproject(b, s.image(), s.k, s.camera_to_world);
    EXPECT_FALSE(d.ok);
    EXPECT_EQ(d.reason_if_not_ok, "empty box");
  }
}

TEST(Backproject, NoValidDepthIsNotOk) {
  Scene s;
  for (float fill : {kNaN, 0.0f, 0.05f, 50.0f}) {  // holes, zeros, too near, too far
    std::fill(s.depth.begin(), s.depth.end(), fill);
    const Detection3D d = backproject({100, 100, 200, 200}, s.image(), s.k, s.camera_to_world);
    EXPECT_FALSE(d.ok);
    EXPECT_EQ(d.valid_pixels, 0);
    EXPECT_NE(d.reason_if_not_ok.find("too few valid depth pixels"), std::string::npos) << d.reason_if_not_ok;
  }
  // Four valid pixels in the inner box is one too few by default.
  s.depth[static_cast<size_t>(150 * 640 + 150)] = 1.0f;
  s.depth[static_cast<size_t>(150 * 640 + 151)] = 1.0f;
  s.depth[static_cast<size_t>(151 * 640 + 150)] = 1.0f;
  s.depth[static_cast<size_t>(151 * 640 + 151)] = 1.0f;
  const Detection3D d = backproject({100, 100, 200, 200}, s.image(), s.k, s.camera_to_world);
  EXPECT_FALSE(d.ok);
  EXPECT_EQ(d.valid_pixels, 4);
  BackprojectOptions lenient;
  lenient.min_valid_pixels = 4;
  EXPECT_TRUE(backproject({100, 100, 200, 200}, s.image(), s.k, s.camera_to_world, lenient).ok);
}

TEST(Backproject, ConfigurationErrorsThrow) {
  Scene s;
  const PixelBox b{100, 100, 200, 200};
  CameraIntrinsics wrong_size = s.k;
  wrong_size.width = 320;
  EXPECT_THROW(backproject(b, s.image(), wrong_size, s.camera_to_world), gnnav::Error);
  CameraIntrinsics zero_focal = s.k;
  zero_focal.fx = 0;
  EXPECT_THROW(backproject(b, s.image(), zero_focal, s.camera_to_world), gnnav::Error);
  EXPECT_THROW(backproject(b, DepthImage{640, 480, nullptr}, s.k, s.camera_to_world), gnnav::Error);
  BackprojectOptions bad;
  bad.inner_fraction = 0;
  EXPECT_THROW(backproject(b, s.image(), s.k, s.camera_to_world, bad), gnnav::Error);
}

const Eigen::Vector3d kTruth(1.2, -0.4, 0.9);

// 10 views with 1 cm Gaussian noise per axis, then 3 gross outliers 1 m away, all on the same
// side (the worst case for a bounded-influence loss).
std::vector<Eigen::Vector3d> noisy_views_with_outliers() {
  Rng rng(2024);
  std::vector<Eigen::Vector3d> x;
  for (int i = 0; i < 10; ++i)
    x.push_back(kTruth + Eigen::Vector3d(gaussian(rng, 0.01), gaussian(rng, 0.01), gaussian(rng, 0.01)));
  for (int i = 0; i < 3; ++i)
    x.push_back(kTruth + Eigen::Vector3d(1.0, 0, 0) +
                Eigen::Vector3d(gaussian(rng, 0.01), gaussian(rng, 0.01), gaussian(rng, 0.01)));
  return x;
}

TEST(Fusion, IgnoresGrossOutliers) {
  const std::vector<Eigen::Vector3d> x = noisy_views_with_outliers();
  const FusionSummary s = fuse_observations(x, {});
  const double error = (s.position - kTruth).norm();
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : x) mean += p / static_cast<double>(x.size());
  std::printf("[ measured ] fusion: error %.4f m (plain mean %.4f m)\n  %s\n", error, (mean - kTruth).norm(),
              s.report.c_str());
  EXPECT_LT(error, 0.02);
  EXPECT_EQ(s.observations, 13);
  EXPECT_EQ(s.inliers, 10);
  EXPECT_TRUE(s.converged);
  EXPECT_GE(s.solves, 2);
  EXPECT_LT(s.final_cost, s.initial_cost);
}

TEST(Fusion, WithoutTheRefitHuberLeavesABias) {
  // Documents why refit_without_outliers exists: 3 outliers each pull with force ~a, so the
  // Huber-only estimate moves by about 3 * a / 10 = 3 cm towards them.
  FusionOptions o;
  o.refit_without_outliers = false;
  const FusionSummary huber_only = fuse_observations(noisy_views_with_outliers(), {}, o);
  const FusionSummary refit = fuse_observations(noisy_views_with_outliers(), {});
  const double e_huber = (huber_only.position - kTruth).norm();
  const double e_refit = (refit.position - kTruth).norm();
  std::printf("[ measured ] Huber only: error %.4f m; with refit %.4f m\n", e_huber, e_refit);
  EXPECT_EQ(huber_only.solves, 1);
  EXPECT_EQ(huber_only.inliers, 10);
  EXPECT_TRUE(huber_only.converged);
  EXPECT_GT(e_huber, e_refit);
}

TEST(Fusion, WeightsMultiplyTheLoss) {
  // 4 cm apart, within the quadratic part of the Huber loss: the weighted mean.
  const Eigen::Vector3d a(0, 0, 1), b(0.04, 0, 1);
  const FusionSummary s = fuse_observations({a, b}, {3.0, 1.0});
  EXPECT_NEAR((s.position - Eigen::Vector3d(0.01, 0, 1)).norm(), 0, 1e-6);
  EXPECT_EQ(s.inliers, 2);
}

TEST(Fusion, ASingleObservationIsItself) {
  const FusionSummary s = fuse_observations({kTruth}, {});
  EXPECT_NEAR((s.position - kTruth).norm(), 0, 1e-12);
  EXPECT_EQ(s.observations, 1);
  EXPECT_EQ(s.inliers, 1);
  EXPECT_TRUE(s.converged) << s.report;
  EXPECT_EQ(s.final_cost, 0);
}

TEST(Fusion, InvalidInputThrows) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(fuse_observations({}, {}), gnnav::Error);
  EXPECT_THROW(fuse_observations({kTruth, kTruth}, {1.0}), gnnav::Error);
  EXPECT_THROW(fuse_observations({kTruth, Eigen::Vector3d(0, nan, 0)}, {}), gnnav::Error);
  EXPECT_THROW(fuse_observations({kTruth}, {nan}), gnnav::Error);
  EXPECT_THROW(fuse_observations({kTruth}, {-1.0}), gnnav::Error);
  FusionOptions bad;
  bad.huber_scale_m = 0;
  EXPECT_THROW(fuse_observations({kTruth}, {}, bad), gnnav::Error);
}

}  // namespace
}  // namespace gnnav::runtime
