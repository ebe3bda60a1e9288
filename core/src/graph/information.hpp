#pragma once
// How well the graph constrains its variables: the smallest eigenvalue of JᵀJ over chosen
// parameter blocks (degeneracy), and marginal covariances with a rank-deficiency fallback.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <ceres/problem.h>

namespace wisp {

/// Smallest eigenvalue of JᵀJ restricted to `blocks`, J being the Jacobian of `residuals`
/// (whitened and robustified, in the blocks' tangent spaces) with every other block held at
/// its value: the *conditional* information of these blocks given the rest of the graph.
/// Blocks marked constant are made variable for the evaluation only. 0 when no residual is
/// given; NaN when a block is not in the problem or the evaluation fails.
double smallest_information_eigenvalue(ceres::Problem* problem, const std::vector<double*>& blocks,
                                       const std::vector<ceres::ResidualBlockId>& residuals,
                                       int threads);

struct CovarianceOptions {
  int threads = 1;
  /// DENSE_SVD fallback only up to this tangent size (it is cubic in it).
  int max_dense_size = 1500;
};

/// Which algorithm produced the covariances.
enum class CovarianceOutcome { kSparseQr, kDenseSvd, kFailed };
const char* to_string(CovarianceOutcome outcome);

/// Marginal covariance of each block of `blocks` (each its own square matrix, in the block's
/// tangent space). Tries Ceres' default (SPARSE_QR, which refuses a rank-deficient Jacobian),
/// then DENSE_SVD with null_space_rank = -1 (a pseudo-inverse: directions the data leave free
/// get zero variance, so treat its output as a lower bound there). On failure every matrix is
/// NaN. Never throws.
CovarianceOutcome compute_covariances(ceres::Problem* problem, const std::vector<double*>& blocks,
                                      const CovarianceOptions& options,
                                      std::vector<Eigen::MatrixXd>* covariances);

}  // namespace wisp
