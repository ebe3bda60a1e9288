#pragma once
// Square-root information matrices: residual functors multiply their raw error by S, where
// SᵀS = information, so that a squared residual norm is a Mahalanobis distance.
#include <Eigen/Core>
#include <Eigen/Eigenvalues>

namespace wisp {

/// S with SᵀS = information, for a symmetric positive semi-definite information matrix.
/// Negative eigenvalues (round-off) are clamped to zero, so rank-deficient input is fine.
template <int N>
Eigen::Matrix<double, N, N> sqrt_information(const Eigen::Matrix<double, N, N>& information) {
  const Eigen::Matrix<double, N, N> sym = 0.5 * (information + information.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix<double, N, N>> eig(sym);
  const Eigen::Matrix<double, N, 1> root = eig.eigenvalues().cwiseMax(0.0).cwiseSqrt();
  return root.asDiagonal() * eig.eigenvectors().transpose();
}

/// S with SᵀS = covariance⁻¹. The covariance must be positive definite.
template <int N>
Eigen::Matrix<double, N, N> sqrt_information_from_covariance(
    const Eigen::Matrix<double, N, N>& covariance) {
  return sqrt_information<N>(covariance.inverse());
}

/// The planar block [x y yaw] (indices 0, 1, 5 of the tangent order) of a 6×6 matrix.
inline Eigen::Matrix3d planar_block(const Eigen::Matrix<double, 6, 6>& m) {
  const int idx[3] = {0, 1, 5};
  Eigen::Matrix3d out;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) out(r, c) = m(idx[r], idx[c]);
  return out;
}

}  // namespace wisp
