#pragma once
// Motion-only bundle adjustment: the camera pose that best reprojects the frame's matched 3-D
// points (fixed), with a Huber loss and rounds of chi-square outlier rejection. Also reports
// the smallest eigenvalue of JᵀJ and the pose covariance, both over the right perturbation
// [tx ty tz rx ry rz] of the camera-to-world pose.
#include <vector>

#include "frame.hpp"
#include "wisp/geometry.hpp"

namespace wisp::vision {

struct PoseOptimizerOptions {
  int rounds = 4;              ///< optimise / reclassify rounds
  int iterations = 10;         ///< Levenberg-Marquardt iterations per round
  double bf = 40.0;            ///< virtual stereo baseline times fx (px·m) of the depth residual
  double chi2_mono = 5.991;    ///< 95 % of chi-square, 2 dof (keypoints without depth)
  double chi2_rgbd = 7.815;    ///< 95 % of chi-square, 3 dof
};

struct PoseResult {
  int inliers = 0;
  double min_eigenvalue = 0;   ///< smallest eigenvalue of JᵀJ (whitened, 6x6)
  Matrix6d covariance = Matrix6d::Identity();
  bool ok = false;
};

/// Refines f.T_wc from the keypoints with f.matched set; marks f.outlier.
PoseResult optimise_pose(Frame& f, const std::vector<double>& scales, const PoseOptimizerOptions& o);

}  // namespace wisp::vision
