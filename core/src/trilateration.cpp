// Least-squares trilateration: a closed-form linear start refined by Gauss-Newton.
//
// Linear start. With anchors a_i = c + u_i about their centroid c and the unknown x = c + y,
// |y − u_i|² = r_i² averaged over i gives |y|² = mean(r²) − mean(|u|²); subtracting that from
// each equation leaves the linear system 2·u_iᵀ·y = |u_i|² − r_i² − mean(|u|²) + mean(r²).
// Its minimum-norm solution is used even when the anchors are degenerate, so a failed result
// still carries the best-effort point (for collinear anchors: the right place along the line).
//
// Refinement: Gauss-Newton on (|x − a_i| − r_i)/σ_i with a pseudo-inverse step and
// backtracking, so it never increases the cost and never steps along a direction the
// anchors do not observe.
#include "wisp/trilateration.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace wisp {
namespace {

// Smallest / largest singular value of the centred anchors below which the anchors are taken
// as collinear (2-D) or coplanar (3-D).
constexpr double kMinGeometryRatio = 1e-3;
constexpr int kMaxIterations = 50;

double cost(const Eigen::MatrixXd& anchors, const Eigen::VectorXd& ranges,
            const Eigen::VectorXd& sigmas, const Eigen::VectorXd& x) {
  double c = 0;
  for (Eigen::Index i = 0; i < anchors.rows(); ++i) {
    const double e = ((x - anchors.row(i).transpose()).norm() - ranges(i)) / sigmas(i);
    c += e * e;
  }
  return c;
}

}  // namespace

TrilaterationResult trilaterate(const std::vector<Eigen::Vector3d>& anchor_list,
                                const std::vector<double>& range_list,
                                const std::vector<double>& sigma_list, int dim) {
  TrilaterationResult result;
  result.covariance.setConstant(std::numeric_limits<double>::quiet_NaN());
  const size_t n = anchor_list.size();
  if ((dim != 2 && dim != 3) || n == 0 || range_list.size() != n ||
      (!sigma_list.empty() && sigma_list.size() != n)) {
    return result;
  }

  Eigen::MatrixXd A(n, dim);
  Eigen::VectorXd r(n), s(n);
  for (size_t i = 0; i < n; ++i) {
    A.row(i) = anchor_list[i].head(dim).transpose();
    r(i) = range_list[i];
    s(i) = sigma_list.empty() ? 1.0 : sigma_list[i];
    if (!(s(i) > 0) || !std::isfinite(s(i))) s(i) = 1.0;
  }
  const Eigen::VectorXd c = A.colwise().mean().transpose();
  const Eigen::MatrixXd U = A.rowwise() - c.transpose();

  // Geometry: the spread of the anchors in their least-spread direction.
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(U);
  const Eigen::VectorXd sv = svd.singularValues();
  const bool enough = n >= static_cast<size_t>(dim + 1);
  const bool spread = sv.size() == dim && sv(0) > 0 && sv(dim - 1) >= kMinGeometryRatio * sv(0);

  // Linear start (minimum norm about the centroid).
  const double mean_u2 = U.rowwise().squaredNorm().mean();
  const double mean_r2 = r.squaredNorm() / static_cast<double>(n);
  Eigen::VectorXd b(n);
  for (size_t i = 0; i < n; ++i) b(i) = U.row(i).squaredNorm() - r(i) * r(i) - mean_u2 + mean_r2;
  Eigen::VectorXd x = c;
  if (n >= 2) {
    const Eigen::MatrixXd M = 2.0 * U;
    x = c + M.completeOrthogonalDecomposition().solve(b);
  }
  if (!x.allFinite()) x = c;

  // Gauss-Newton refinement.
  double f = cost(A, r, s, x);
  Eigen::MatrixXd H(dim, dim);
  for (int it = 0; it < kMaxIterations; ++it) {
    Eigen::MatrixXd J(n, dim);
    Eigen::VectorXd e(n);
    for (size_t i = 0; i < n; ++i) {
      const Eigen::VectorXd d = x - A.row(i).transpose();
      const double dist = std::max(d.norm(), 1e-12);
      J.row(i) = d.transpose() / (dist * s(i));
      e(i) = (dist - r(i)) / s(i);
    }
    H = J.transpose() * J;
    const Eigen::VectorXd step = -H.completeOrthogonalDecomposition().solve(J.transpose() * e);
    if (!step.allFinite()) break;
    double scale = 1.0;
    bool improved = false;
    for (int k = 0; k < 20; ++k, scale *= 0.5) {
      const Eigen::VectorXd candidate = x + scale * step;
      const double fc = cost(A, r, s, candidate);
      if (fc <= f) {
        x = candidate;
        improved = fc < f;
        f = fc;
        break;
      }
    }
    if (!improved || scale * step.norm() < 1e-12 * (1.0 + x.norm())) break;
  }

  // Information at the solution.
  Eigen::MatrixXd J(n, dim);
  double sum_sq = 0;
  for (size_t i = 0; i < n; ++i) {
    const Eigen::VectorXd d = x - A.row(i).transpose();
    const double dist = std::max(d.norm(), 1e-12);
    J.row(i) = d.transpose() / (dist * s(i));
    sum_sq += (dist - r(i)) * (dist - r(i));
  }
  H = J.transpose() * J;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(H);
  const double lambda_min = eig.eigenvalues()(0);
  const double lambda_max = eig.eigenvalues()(dim - 1);

  result.position.setZero();
  result.position.head(dim) = x;
  result.rms_residual_m = std::sqrt(sum_sq / static_cast<double>(n));
  result.min_eigenvalue = lambda_min;
  result.ok = enough && spread && x.allFinite() && lambda_min > 1e-12 * std::max(lambda_max, 1.0);
  if (result.ok) {
    result.covariance.setZero();
    result.covariance.topLeftCorner(dim, dim) = H.inverse();
  }
  return result;
}

}  // namespace wisp
