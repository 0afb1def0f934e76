#pragma once
// Object localisation for the on-robot runtime (optional component, needs Ceres).
//
// Two steps turn detector output into one 3D position per object:
//   1. backproject(): one RGB-D detection (a pixel box plus the registered depth image) to a
//      3D point in the world frame. The point is on the visible surface of the object (the
//      depth camera sees surfaces), not its volumetric centre, which would need the object's
//      size.
//   2. fuse_observations(): repeated views of the same object to one robust estimate, with
//      Ceres, so a few wrong associations or bad depth readings do not drag the result.
//
// Conventions: pinhole camera, optical frame (z forward, x right, y down); pixel centres at
// integer coordinates (OpenCV / ROS), so pixel (u, v) looks along ((u - cx) / fx,
// (v - cy) / fy, 1); depth images hold z-depth in metres, registered to the colour image.
//
// Errors: bad *data* (a box off the image, holes in the depth) is ordinary on a robot and
// gives ok == false with a reason. Bad *configuration* or arguments that are a programming
// error (invalid intrinsics or options, empty input to the fusion) throw gnnav::Error.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <string>
#include <vector>

namespace gnnav::runtime {

// Pinhole intrinsics of the depth-registered colour camera.
struct CameraIntrinsics {
  double fx = 0, fy = 0;      // focal lengths in pixels, > 0
  double cx = 0, cy = 0;      // principal point in pixels
  int width = 0, height = 0;  // image size; must equal the depth image's size
};

// A detector box, inclusive-exclusive: columns x_min .. x_max - 1, rows y_min .. y_max - 1.
// It may extend beyond the image (detectors predict truncated objects that way).
struct PixelBox {
  int x_min = 0, y_min = 0, x_max = 0, y_max = 0;
};

// A view of a depth image; not owned. Row-major, width * height floats, metres; 0 or NaN
// means "no reading" (the conventions of the common RGB-D drivers).
struct DepthImage {
  int width = 0, height = 0;
  const float* metres = nullptr;
};

struct BackprojectOptions {
  // Depth readings outside [min_depth_m, max_depth_m] are ignored: below the sensor's minimum
  // range they are noise, far beyond the working range they are unreliable. Default
  // 0.1 .. 10 m covers common structured-light and stereo sensors.
  double min_depth_m = 0.1;
  double max_depth_m = 10.0;
  // Fraction of the box's width and height, centred, whose depths are used. Box borders hit
  // the background (and the object's own silhouette is rarely a rectangle), the central part
  // hits the object. In (0, 1]; default 0.5, i.e. the central quarter of the area.
  double inner_fraction = 0.5;
  // Fewer valid depths than this in the inner box and the median is not trusted: ok = false.
  // >= 1; default 5.
  int min_valid_pixels = 5;
};

struct Detection3D {
  Eigen::Vector3d position_world = Eigen::Vector3d::Zero();  // meaningful only if ok
  double depth_m = 0;                                        // the median z-depth used, metres
  int valid_pixels = 0;                                      // valid depths found in the inner box
  bool ok = false;
  std::string reason_if_not_ok;  // empty when ok
};

// Back-projects one detection. The object's depth is the median of the valid depths in the
// inner part of the box clipped to the image (the median ignores the background and holes
// as long as the object covers most of it); the position is the ray through the centre of
// the box as given (not as clipped: for a truncated object the detector's full box is the
// better estimate of where its centre is) scaled to that depth, then moved to the world.
// Limitation: the box centre is the centre of the silhouette, which for a deep object far
// off the optical axis includes a side face and so lies towards the axis from the front
// face's centre (for a 30 cm deep object at 1.5 m: 4 mm when 20 cm off axis, 6 cm when 90 cm).
// Never reads outside the image. An empty box, a box entirely outside the image or too few
// valid depths give ok == false with a reason.
// Throws gnnav::Error for invalid intrinsics (fx, fy not finite and > 0, size not equal to
// the depth image's), a null or empty depth image, a non-finite pose, or invalid options.
Detection3D backproject(const PixelBox& box, const DepthImage& depth, const CameraIntrinsics& intrinsics,
                        const Eigen::Isometry3d& camera_to_world, const BackprojectOptions& options = {});

struct FusionOptions {
  // Scale a of the Huber loss, metres: residuals shorter than a are weighted as in ordinary
  // least squares, longer ones with influence capped at a. It should be a few times the noise
  // of one observation. Default 0.10 m, for depth-camera noise of a few centimetres. > 0.
  double huber_scale_m = 0.10;
  // Maximum Levenberg-Marquardt iterations per solve. The problem is small and convex, so a
  // handful suffice; the cap only bounds time on pathological input. >= 1; default 50.
  int max_iterations = 50;
  // Observations farther than this from the result are outliers (wrong associations, depth
  // on the background). They are not counted in FusionSummary::inliers and, if
  // refit_without_outliers, are dropped for a refit. Default 0.5 m: well beyond the noise, well
  // below the distance between different objects. > 0.
  double outlier_distance_m = 0.5;
  // Huber bounds an outlier's pull but does not remove it: k outliers on one side shift the
  // result by about k * a / n. With this set, the fusion re-solves on the inliers only until
  // the inlier set no longer changes (at most max_refits times), which removes that bias.
  // Default true.
  bool refit_without_outliers = true;
  int max_refits = 3;  // >= 0
};

struct FusionSummary {
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  int observations = 0;  // given
  int inliers = 0;       // within outlier_distance_m of position
  int iterations = 0;    // Levenberg-Marquardt iterations, summed over all solves
  int solves = 0;        // 1 + refits
  // Ceres' objective 1/2 sum w_i rho(|p - x_i|^2) over the observations the last solve used
  // (the inliers after a refit, else all), at the component-wise median and at the result:
  // comparable, final <= initial, and final_cost / inliers is a noise-level check.
  double initial_cost = 0;
  double final_cost = 0;
  bool converged = false;  // every solve ended by Ceres' convergence tests
  std::string report;      // one line, for logs
};

// Fuses repeated observations of one object: minimises sum_i w_i * rho(|p - x_i|^2) with
// rho = Huber(huber_scale_m), from the component-wise median (a robust start, so LM begins in
// the basin the inliers define), then optionally refits on the inliers.
// weights: empty means all 1; otherwise one per observation, finite and > 0.
// Throws gnnav::Error for no observations, a weights size mismatch, non-finite positions,
// non-finite or non-positive weights, or invalid options.
FusionSummary fuse_observations(const std::vector<Eigen::Vector3d>& positions, const std::vector<double>& weights,
                                const FusionOptions& options = {});

}  // namespace gnnav::runtime
