#pragma once
// Frame-to-frame point-to-plane ICP on the depth images alone: the fallback motion when the
// ORB tracker is lost for want of texture or light but the walls still have a shape (depth is
// infrared: darkness and plain paint do not blind it). Projective data association on a
// subsampled grid, Gauss-Newton with a Huber loss and a Gaussian prior on the motion (the
// constant-velocity guess), so directions the geometry leaves free (along a plain corridor)
// keep the guess instead of drifting. The information matrix JᵀJ is returned as well: it is
// what the estimator weighs the motion by, and its smallest eigenvalue says how well the
// geometry constrains it. OpenCV's rgbd ICP odometry returns neither the information nor a
// way to add the prior, hence this small solver.
#include <opencv2/core.hpp>

#include "wisp/geometry.hpp"
#include "wisp/sample.hpp"

namespace wisp::vision {

struct DepthIcpOptions {
  int stride = 4;               ///< every stride-th pixel in each direction is a point
  int iterations = 12;          ///< Gauss-Newton iterations
  double max_depth_m = 6.0;     ///< points further away are left out (depth noise grows as z²)
  double max_distance_m = 0.15; ///< an association further apart than this is rejected
  double min_normal_dot = 0.8;  ///< ... and one whose normals disagree more than this
  double max_bend = 0.1;        ///< a point whose neighbours bend away from a line by more
                                ///< than this share of their spacing (a crease) has no normal
  double huber_m = 0.01;        ///< Huber width of the point-to-plane residual
  double sigma_a_m = 0.002;     ///< depth noise σ(z) = a + b z² weighs each residual
  double sigma_b = 0.002;       ///< (1/m)
  double smooth_sigma_px = 3;   ///< Gaussian smoothing of the depth before points and normals
  double degenerate_ratio = 0.002; ///< directions with less information than this share of
                                  ///< the best constrained one are left to the prior
  int min_points = 200;         ///< fewer associations: no result
};

struct DepthIcpResult {
  bool ok = false;
  Eigen::Isometry3d motion = Eigen::Isometry3d::Identity();  ///< previous camera ← current
  Matrix6d information = Matrix6d::Zero();  ///< of the geometry alone (degenerate directions
                                            ///< zero), right perturbation
  double min_eigenvalue = 0;                ///< of `information`
  int points = 0;                           ///< associations at the last iteration
};

/// The motion of the camera from `previous_depth_m` to `current_depth_m` (CV_32F metres, 0 or
/// NaN = no depth, same intrinsics), starting at `guess` and pulled toward it with
/// `prior_information` (6x6 over the right perturbation [t, rotation vector] of the motion).
DepthIcpResult align_depth(const cv::Mat& previous_depth_m, const cv::Mat& current_depth_m,
                           const CameraIntrinsics& k, const Eigen::Isometry3d& guess,
                           const Matrix6d& prior_information, const DepthIcpOptions& o);

}  // namespace wisp::vision
