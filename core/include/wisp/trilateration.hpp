#pragma once
// Least-squares trilateration: a point from ranges to known anchors. Used to initialise a
// landmark (AP, beacon) from its first readings, by the graph backend and the EKF alike.
#include <vector>

#include <Eigen/Core>

namespace wisp {

struct TrilaterationResult {
  bool ok = false;                      ///< false when the anchors cannot fix the point
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();  ///< from the Gauss-Newton Hessian
  double rms_residual_m = 0;
  double min_eigenvalue = 0;            ///< of JᵀJ (whitened): how well the geometry fixes it
};

/// Solves for the point at `ranges` (metres, standard deviations `sigmas`) from `anchors`,
/// in `dim` = 2 (z ignored, returned 0) or 3 dimensions: a linear solution (differences of
/// squared ranges) refined by Gauss-Newton. Fails (ok = false) with fewer than dim + 1 anchors
/// or when the anchors are (nearly) collinear (coplanar in 3-D).
TrilaterationResult trilaterate(const std::vector<Eigen::Vector3d>& anchors,
                                const std::vector<double>& ranges,
                                const std::vector<double>& sigmas, int dim);

}  // namespace wisp
