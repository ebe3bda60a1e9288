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

#include <array>
#include <cstddef>
#include <vector>

#include "motion_error.hpp"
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
  double mean_depth_m = 0;                  ///< of those associations
};

/// How much ICP's information JᵀJ overstates, per kind of direction, measured on frames
/// another tracker (ORB) measured (IcpCalibration). Directions are the eigenvectors of JᵀJ
/// with rotations counted as displacement at the points' mean depth; a direction's kind is the
/// camera axis it mostly lies along ([t, rotation vector], 6) and its strength, the
/// eigenvalue's share of the largest in decades: decade d holds shares in (10^-(d+1), 10^-d].
/// A plain corridor's axis is as weak as the genuinely weak directions of other places; what
/// sets it apart is the axis it lies along.
struct IcpInflation {
  static constexpr int kAxes = 6, kDecades = 8, kBins = kAxes * kDecades;
  static int bin(int axis, int decade) { return axis * kDecades + decade; }
  /// Variance inflation per bin; 0: the data does not support such directions (they are
  /// dropped, left to the prior).
  std::array<double, kBins> k{};
  bool ready() const {
    for (double x : k)
      if (x > 0) return true;
    return false;
  }
  /// H with each direction's information divided by its bin's inflation.
  void apply(Matrix6d& H, double length_m) const;
};

/// ICP's motions against a reference's (ORB's, of a tracked frame) and the reference's
/// covariance. ICP is run from rest (identity) with no prior to speak of, so each direction
/// shows what the geometry alone finds. Were its information right, the error e along each
/// eigenvector v (eigenvalue λ) would have λ (vᵀe)² ~ χ²(1), plus the reference's own error
/// λ vᵀCv; the inflation k of a bin solves median(λ (vᵀe)² / (k + λ vᵀCv)) = median of
/// χ²(1). A direction ICP cannot resolve (a plain corridor's axis, where it stays near where it
/// started) comes out with k as large as its error. A direction ICP resolves better than the
/// reference can check is stated no better than the reference (k = median λ vᵀCv).
class IcpCalibration {
 public:
  explicit IcpCalibration(size_t min_samples = 30) : min_samples_(min_samples) {}
  /// ICP's result from rest and the reference's motion (previous camera ← current) with its
  /// covariance (right perturbation).
  void add(const DepthIcpResult& icp, const Eigen::Isometry3d& reference_motion,
           const Matrix6d& reference_covariance);
  /// Directions seen so far per bin (IcpInflation::bin).
  size_t samples(int bin) const { return bins_[static_cast<size_t>(bin)].size(); }
  /// The inflation of each bin with at least min_samples directions.
  IcpInflation inflation() const;

 private:
  struct Sample {
    double z2, reference;  ///< λ (vᵀe)²; λ vᵀCv
  };
  size_t min_samples_;
  std::array<std::vector<Sample>, IcpInflation::kBins> bins_;
};

/// The motion of the camera from `previous_depth_m` to `current_depth_m` (CV_32F metres, 0 or
/// NaN = no depth, same intrinsics), starting at `guess` and pulled toward it with
/// `prior_information` (6x6 over the right perturbation [t, rotation vector] of the motion).
/// With `inflation` (ready) the information returned has each direction's divided by its
/// measured inflation (those of a kind without data dropped).
DepthIcpResult align_depth(const cv::Mat& previous_depth_m, const cv::Mat& current_depth_m,
                           const CameraIntrinsics& k, const Eigen::Isometry3d& guess,
                           const Matrix6d& prior_information, const DepthIcpOptions& o,
                           const IcpInflation* inflation = nullptr);

}  // namespace wisp::vision
