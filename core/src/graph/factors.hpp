#pragma once
// Measurement -> Ceres cost function, for either pose parameterisation. Each builder wraps one
// residual functor of wisp/residuals/ in an AutoDiffCostFunction; the block layout is:
//   se2 pose: [x y θ] (3)            se3 pose: translation (3), quaternion (4)
//   landmark: position (Dim = 2 in se2, 3 in se3)   path loss: [P(d0), η] (2)
// The pose builders return nullptr when the whitening matrix is not finite (e.g. an
// information so large its square root overflows): such a factor would poison every solve.
#include <memory>

#include <ceres/cost_function.h>
#include <ceres/loss_function.h>

#include "graph/graph_options.hpp"
#include "wisp/geometry.hpp"

namespace wisp {

/// Kinds of factor, for metrics and for choosing a loss.
enum class FactorType : int {
  kPrior = 0,
  kRelativePose,
  kPoseFix,
  kRssi,
  kRange,
  kLoopClosure,
  kPathLossPrior,
  kModel,  ///< a plugin's PoseResidualModel (graph/model_factor.hpp)
};
inline constexpr int kNumFactorTypes = 8;
const char* to_string(FactorType type);

/// A Ceres loss for the options (nullptr for none). The caller owns it.
std::unique_ptr<ceres::LossFunction> make_loss(const LossOptions& options);

/// Robust inverse of a covariance: eigenvalues are floored at 1e-12 of the largest (and at
/// 1e-18), so a singular or slightly indefinite covariance gives a large, finite information.
template <int N>
Eigen::Matrix<double, N, N> information_from_covariance(const Eigen::Matrix<double, N, N>& cov);

/// Motion `delta` from pose a to pose b with `covariance` (tangent order of measurement.hpp).
/// se2 uses the [x y yaw] block of the covariance (the marginal over the plane).
ceres::CostFunction* make_relative_pose_cost(bool se3, const Pose3& delta,
                                             const Matrix6d& covariance);

/// An absolute pose with `information` (may be rank deficient). se2 uses the [x y yaw] block
/// of the information (conditioning on the out-of-plane components).
ceres::CostFunction* make_pose_fix_cost(bool se3, const Pose3& fix, const Matrix6d& information);

/// Range from the robot position to a point landmark.
ceres::CostFunction* make_range_cost(bool se3, double range_m, double sigma_m);

/// One RSSI reading: robot, AP position, AP path loss.
ceres::CostFunction* make_rssi_cost(bool se3, double rssi_dbm, double sigma_db,
                                    const GraphOptions& options);

/// Per-AP path loss toward the global model.
ceres::CostFunction* make_path_loss_prior_cost(const GraphOptions& options);

/// The RSSI residual in dB (measured − predicted) at the current values, for sigma_db.
double rssi_residual_db(bool se3, double rssi_dbm, const double* robot, const double* ap,
                        const double* path_loss, const GraphOptions& options);

}  // namespace wisp
