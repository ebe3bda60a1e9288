#include "motion_model.hpp"

#include <Eigen/Cholesky>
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

void sample_human_step(double& x, double& y, double& theta, double dt,
                       const HumanMotionOptions& o, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  const double pick = u(rng);
  double turn = o.ahead_sigma_rad * n(rng);
  if (pick < o.p_left)
    turn = M_PI / 2 + o.turn_sigma_rad * n(rng);
  else if (pick < o.p_left + o.p_right)
    turn = -M_PI / 2 + o.turn_sigma_rad * n(rng);
  else if (pick < o.p_left + o.p_right + o.p_back)
    turn = M_PI + o.turn_sigma_rad * n(rng);
  theta = std::remainder(theta + turn, 2.0 * M_PI);
  const double speed = std::max(0.0, o.speed_mps + o.speed_sigma_mps * n(rng));
  x += speed * dt * std::cos(theta);
  y += speed * dt * std::sin(theta);
}

}  // namespace wisp::pf
