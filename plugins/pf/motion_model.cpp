#include "motion_model.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>

#include "wisp/residuals/whitening.hpp"

namespace wisp::pf {

void ComposedMotion::add(const RelativePose& m) {
  const Pose2 d = m.delta.to_pose2();
  const Eigen::Matrix3d cd = planar_block(m.covariance);
  const double c = std::cos(delta_.z()), s = std::sin(delta_.z());
  Eigen::Matrix3d F = Eigen::Matrix3d::Identity();
  F(0, 2) = -s * d.x - c * d.y;
  F(1, 2) = c * d.x - s * d.y;
  Eigen::Matrix3d G = Eigen::Matrix3d::Identity();
  G.topLeftCorner<2, 2>() << c, -s, s, c;
  covariance_ = F * covariance_ * F.transpose() + G * cd * G.transpose();
  delta_ += Eigen::Vector3d(c * d.x - s * d.y, s * d.x + c * d.y, d.theta);
  ++count_;
}

Eigen::Matrix3d ComposedMotion::cholesky(double min_sigma_m, double min_sigma_rad) const {
  Eigen::Matrix3d c = 0.5 * (covariance_ + covariance_.transpose());
  c += Eigen::Vector3d(min_sigma_m * min_sigma_m, min_sigma_m * min_sigma_m,
                       min_sigma_rad * min_sigma_rad)
           .asDiagonal();
  return Eigen::LLT<Eigen::Matrix3d>(c).matrixL();
}

void sample_relative(double& x, double& y, double& theta, const Eigen::Vector3d& delta,
                     const Eigen::Matrix3d& L, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  const Eigen::Vector3d z(n(rng), n(rng), n(rng));
  const Eigen::Vector3d d = delta + L * z;
  const double c = std::cos(theta), s = std::sin(theta);
  x += c * d.x() - s * d.y();
  y += s * d.x() + c * d.y();
  theta = std::remainder(theta + d.z(), 2.0 * M_PI);
}

namespace {

// The mixture's branch probabilities (left, right, back; ahead is the rest) given the
// evidence: p_b exp(e_b) / Σ p exp(e), the exponents taken relative to their largest.
struct TurnOdds {
  double left, right, back;
};
TurnOdds turn_odds(const HumanMotionOptions& o, const TurnEvidence& e) {
  const double top = std::max(std::max(e.ahead, e.left), std::max(e.right, e.back));
  const double ahead =
      std::max(0.0, 1.0 - o.p_left - o.p_right - o.p_back) * std::exp(e.ahead - top);
  const double left = o.p_left * std::exp(e.left - top), right = o.p_right * std::exp(e.right - top),
               back = o.p_back * std::exp(e.back - top);
  const double sum = ahead + left + right + back;
  if (!(sum > 0)) return {o.p_left, o.p_right, o.p_back};  // no branch possible: no evidence
  return {left / sum, right / sum, back / sum};
}

}  // namespace

void sample_human_step(double& x, double& y, double& theta, double dt,
                       const HumanMotionOptions& o, std::mt19937_64& rng,
                       const TurnEvidence* evidence) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  const TurnOdds p = evidence ? turn_odds(o, *evidence) : TurnOdds{o.p_left, o.p_right, o.p_back};
  const double pick = u(rng);
  double turn = o.ahead_sigma_rad * n(rng);
  if (pick < p.left)
    turn = M_PI / 2 + o.turn_sigma_rad * n(rng);
  else if (pick < p.left + p.right)
    turn = -M_PI / 2 + o.turn_sigma_rad * n(rng);
  else if (pick < p.left + p.right + p.back)
    turn = M_PI + o.turn_sigma_rad * n(rng);
  theta = std::remainder(theta + turn, 2.0 * M_PI);
  const double speed = std::max(0.0, o.speed_mps + o.speed_sigma_mps * n(rng));
  x += speed * dt * std::cos(theta);
  y += speed * dt * std::sin(theta);
}

}  // namespace wisp::pf
