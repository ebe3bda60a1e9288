#include "ekf_filter.hpp"

#include <cmath>

#include <Eigen/Cholesky>

namespace wisp::ekf {

Filter::Filter() { reset(Pose2(), 1e-3, 1e-3); }

void Filter::reset(const Pose2& pose, double sigma_xy, double sigma_theta) {
  x_ = Eigen::Vector3d(pose.x, pose.y, pose.theta);
  P_ = Eigen::Vector3d(sigma_xy * sigma_xy, sigma_xy * sigma_xy, sigma_theta * sigma_theta)
           .asDiagonal();
}

void Filter::predict(const Pose2& d, const Eigen::Matrix3d& q) {
  const double c = std::cos(x_(2)), s = std::sin(x_(2));
  // Paper eq. 2-4 generalised: x' = x + R(θ)·[dx dy], θ' = θ + dθ.
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -s * d.x - c * d.y;
  F(1, 2) = c * d.x - s * d.y;
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
  G.topLeftCorner<2, 2>() << c, -s, s, c;
  x_(0) += c * d.x - s * d.y;
  x_(1) += s * d.x + c * d.y;
  x_(2) = wrap_angle(x_(2) + d.theta);
  const int n = size();
  // Only the robot rows and columns change: P_rr ← F P_rr Fᵀ + G Q Gᵀ, P_rm ← F P_rm.
  P_.topLeftCorner<3, 3>() = F * P_.topLeftCorner<3, 3>() * F.transpose() + G * q * G.transpose();
  if (n > kRobot) {
    P_.topRightCorner(3, n - kRobot) = F * P_.topRightCorner(3, n - kRobot);
    P_.bottomLeftCorner(n - kRobot, 3) = P_.topRightCorner(3, n - kRobot).transpose();
  }
}

void Filter::inflate_robot(const Eigen::Matrix3d& q) { P_.topLeftCorner<3, 3>() += q; }

int Filter::augment(const Eigen::VectorXd& value, const Eigen::MatrixXd& g_robot,
                    const Eigen::MatrixXd& cov_self) {
  const int n = size(), m = static_cast<int>(value.size());
  x_.conservativeResize(n + m);
  x_.tail(m) = value;
  Eigen::MatrixXd P = Eigen::MatrixXd::Zero(n + m, n + m);
  P.topLeftCorner(n, n) = P_;
  const Eigen::MatrixXd GPrx = g_robot * P_.topRows(kRobot);  // m × n
  P.block(n, 0, m, n) = GPrx;
  P.block(0, n, n, m) = GPrx.transpose();
  P.block(n, n, m, m) = g_robot * P_.topLeftCorner(kRobot, kRobot) * g_robot.transpose() + cov_self;
  P_ = 0.5 * (P + P.transpose());
  return n;
}

Filter::Outcome Filter::update(const Eigen::VectorXd& r, const Eigen::MatrixXd& J,
                               const std::vector<int>& index, double gate_chi2, double* nis) {
  const int n = size(), m = static_cast<int>(r.size()), k = static_cast<int>(index.size());
  if (!r.allFinite() || !J.allFinite()) return Outcome::kFailed;
  // P Jᵀ through the touched columns only: (n × k)(k × m).
  Eigen::MatrixXd PJt(n, m);
  PJt.setZero();
  for (int j = 0; j < k; ++j) PJt += P_.col(index[j]) * J.col(j).transpose();
  Eigen::MatrixXd S = Eigen::MatrixXd::Identity(m, m);
  for (int j = 0; j < k; ++j) S += J.col(j) * PJt.row(index[j]);
  S = 0.5 * (S + S.transpose());
  Eigen::LLT<Eigen::MatrixXd> llt(S);
  if (llt.info() != Eigen::Success) return Outcome::kFailed;
  const Eigen::VectorXd nu = -r;
  const double d2 = nu.dot(llt.solve(nu));
  if (nis) *nis = d2;
  if (!std::isfinite(d2)) return Outcome::kFailed;
  if (gate_chi2 > 0 && d2 > gate_chi2) return Outcome::kGated;
  const Eigen::MatrixXd K = llt.solve(PJt.transpose()).transpose();  // n × m
  const Eigen::VectorXd dx = K * nu;
  if (!dx.allFinite()) return Outcome::kFailed;
  if (!K.allFinite()) return Outcome::kFailed;
  // Joseph form, expanded: P − K(JP) − (K(JP))ᵀ + K S Kᵀ, with JP = PJtᵀ; in place, each term
  // a rank-m outer product. Symmetric by construction up to round-off, so symmetrise.
  const Eigen::MatrixXd KS = K * S;
  P_.noalias() -= K * PJt.transpose();
  P_.noalias() -= PJt * K.transpose();
  P_.noalias() += KS * K.transpose();
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  x_ += dx;
  x_(2) = wrap_angle(x_(2));
  return Outcome::kApplied;
}

}  // namespace wisp::ekf
