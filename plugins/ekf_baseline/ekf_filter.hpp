#pragma once
// The EKF's state and covariance, and the two operations on them: prediction through a
// planar relative motion, and an update through any whitened residual functor of core's
// residuals/ (evaluated with ceres::Jet for h(x) and H, so the EKF and the graph backend
// share one measurement model).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wisp/geometry.hpp"

namespace wisp::ekf {

/// State [x, y, θ, then per landmark its block (x, y[, P(d0)])], covariance P.
class Filter {
 public:
  static constexpr int kRobot = 3;

  Filter();
  /// Starts at `pose` with a diagonal covariance.
  void reset(const Pose2& pose, double sigma_xy, double sigma_theta);

  /// x ← x ⊕ delta, P ← F P Fᵀ + G Q Gᵀ (Q: covariance of delta over [x y yaw]).
  void predict(const Pose2& delta, const Eigen::Matrix3d& q);
  /// Adds `q` to the robot block (a random walk when no odometry drives the motion).
  void inflate_robot(const Eigen::Matrix3d& q);

  /// Appends a landmark block l = g(robot, o) placed relative to the robot (the inverse
  /// observation model): `g_robot` is ∂g/∂robot (m × 3), `cov_self` the covariance of l given
  /// the robot (through o). P_ll = G P_rr Gᵀ + cov_self, P_lx = G P_rx. Returns the first index.
  int augment(const Eigen::VectorXd& value, const Eigen::MatrixXd& g_robot,
              const Eigen::MatrixXd& cov_self);

  /// Result of an update attempt.
  enum class Outcome { kApplied, kGated, kFailed };
  /// Updates with a whitened residual r(x) (unit covariance) and its Jacobian J over the
  /// state entries `index` (J has index.size() columns): innovation ν = −r, S = J P Jᵀ + I,
  /// gated when νᵀ S⁻¹ ν exceeds `gate_chi2` (≤ 0: never). Covariance by Joseph form
  /// (expanded as P − KJP − (KJP)ᵀ + K S Kᵀ, O(n²m)), symmetrised. Angle wrapped. A
  /// non-finite or non-positive-definite step is refused (kFailed) and the state kept.
  Outcome update(const Eigen::VectorXd& r, const Eigen::MatrixXd& jacobian,
                 const std::vector<int>& index, double gate_chi2, double* nis = nullptr);

  const Eigen::VectorXd& x() const { return x_; }
  const Eigen::MatrixXd& P() const { return P_; }
  Eigen::VectorXd& mutable_x() { return x_; }
  Pose2 robot() const { return {x_(0), x_(1), x_(2)}; }
  int size() const { return static_cast<int>(x_.size()); }

 private:
  Eigen::VectorXd x_;
  Eigen::MatrixXd P_;
};

}  // namespace wisp::ekf
