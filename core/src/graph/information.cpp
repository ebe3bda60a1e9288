#include "graph/information.hpp"

#include <limits>
#include <utility>

#include <Eigen/Eigenvalues>
#include <ceres/covariance.h>
#include <ceres/crs_matrix.h>

namespace wisp {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

double smallest_information_eigenvalue(ceres::Problem* problem, const std::vector<double*>& blocks,
                                       const std::vector<ceres::ResidualBlockId>& residuals,
                                       int threads) {
  if (blocks.empty()) return kNaN;
  for (double* b : blocks) {
    if (!problem->HasParameterBlock(b)) return kNaN;
  }
  if (residuals.empty()) return 0.0;
  std::vector<double*> made_variable;
  for (double* b : blocks) {
    if (problem->IsParameterBlockConstant(b)) {
      problem->SetParameterBlockVariable(b);
      made_variable.push_back(b);
    }
  }
  ceres::Problem::EvaluateOptions eval;
  eval.parameter_blocks = blocks;
  eval.residual_blocks = residuals;
  eval.num_threads = threads;
  ceres::CRSMatrix jac;
  const bool ok = problem->Evaluate(eval, nullptr, nullptr, nullptr, &jac);
  for (double* b : made_variable) problem->SetParameterBlockConstant(b);
  if (!ok || jac.num_cols == 0) return kNaN;

  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(jac.num_rows, jac.num_cols);
  for (int r = 0; r < jac.num_rows; ++r) {
    for (int k = jac.rows[r]; k < jac.rows[r + 1]; ++k) J(r, jac.cols[k]) = jac.values[k];
  }
  const Eigen::MatrixXd H = J.transpose() * J;
  if (!H.allFinite()) return kNaN;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H, Eigen::EigenvaluesOnly);
  return eig.eigenvalues()(0);
}

const char* to_string(CovarianceOutcome outcome) {
  switch (outcome) {
    case CovarianceOutcome::kSparseQr:
      return "sparse_qr";
    case CovarianceOutcome::kDenseSvd:
      return "dense_svd";
    default:
      return "failed";
  }
}

CovarianceOutcome compute_covariances(ceres::Problem* problem, const std::vector<double*>& blocks,
                                      const CovarianceOptions& options,
                                      std::vector<Eigen::MatrixXd>* out) {
  out->clear();
  std::vector<std::pair<const double*, const double*>> pairs;
  for (double* b : blocks) {
    const int n = problem->HasParameterBlock(b) ? problem->ParameterBlockTangentSize(b) : 0;
    out->push_back(Eigen::MatrixXd::Constant(n, n, kNaN));
    if (n > 0) pairs.emplace_back(b, b);
  }
  if (pairs.empty()) return CovarianceOutcome::kFailed;

  // Copies the blocks out of a computed Covariance; false if any is not finite.
  auto extract = [&](ceres::Covariance& cov) {
    for (size_t i = 0; i < blocks.size(); ++i) {
      Eigen::MatrixXd& m = (*out)[i];
      if (m.size() == 0) continue;
      Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> rm(m.rows(), m.cols());
      if (!cov.GetCovarianceBlockInTangentSpace(blocks[i], blocks[i], rm.data())) return false;
      m = rm;
      if (!m.allFinite()) return false;
    }
    return true;
  };
  auto reset = [&] {
    for (Eigen::MatrixXd& m : *out) m.setConstant(kNaN);
  };

  {
    ceres::Covariance::Options co;
    co.num_threads = options.threads;
    ceres::Covariance cov(co);
    if (cov.Compute(pairs, problem) && extract(cov)) return CovarianceOutcome::kSparseQr;
  }
  reset();

  int tangent = 0;
  std::vector<double*> all;
  problem->GetParameterBlocks(&all);
  for (double* b : all) {
    if (!problem->IsParameterBlockConstant(b)) tangent += problem->ParameterBlockTangentSize(b);
  }
  if (tangent <= options.max_dense_size) {
    ceres::Covariance::Options co;
    co.num_threads = options.threads;
    co.algorithm_type = ceres::DENSE_SVD;
    co.null_space_rank = -1;
    co.min_reciprocal_condition_number = 1e-14;
    ceres::Covariance cov(co);
    if (cov.Compute(pairs, problem) && extract(cov)) return CovarianceOutcome::kDenseSvd;
  }
  reset();
  return CovarianceOutcome::kFailed;
}

}  // namespace wisp
