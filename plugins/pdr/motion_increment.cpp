#include "motion_increment.hpp"

#include <Eigen/Geometry>
#include <cmath>

namespace wisp::pdr {

void MotionIncrement::restart(double t, const Eigen::Vector3d& pose) {
  t_start_ = t;
  start_ = pose;
  world_xy_.setZero();
  steps_ = 0;
}

void MotionIncrement::add_step(double length, double heading, const StepNoise& noise) {
  const Eigen::Rotation2Dd r(heading);
  const double along = noise.stride_fraction * length, across = noise.direction_rad * length;
  world_xy_ += r.toRotationMatrix() * Eigen::Vector2d(along * along, across * across).asDiagonal() *
               r.toRotationMatrix().transpose();
  ++steps_;
}

RelativePose MotionIncrement::finish(double t, const Eigen::Vector3d& pose,
                                     const StepNoise& noise) const {
  const Eigen::Matrix2d to_start = Eigen::Rotation2Dd(-start_.z()).toRotationMatrix();
  RelativePose m;
  m.t_from = t_start_;
  m.t_to = t;
  const Eigen::Vector2d d = to_start * (pose.head<2>() - start_.head<2>());
  m.delta = Pose3::from_pose2(Pose2(d.x(), d.y(), pose.z() - start_.z()));
  const double min_m2 = noise.min_sigma_m * noise.min_sigma_m;
  const double min_rad2 = noise.min_sigma_rad * noise.min_sigma_rad;
  m.covariance = Matrix6d::Zero();
  m.covariance.topLeftCorner<2, 2>() =
      to_start * world_xy_ * to_start.transpose() + min_m2 * Eigen::Matrix2d::Identity();
  m.covariance(2, 2) = min_m2;
  m.covariance(3, 3) = m.covariance(4, 4) = min_rad2;
  const double dt = std::max(0.0, t - t_start_);
  m.covariance(5, 5) =
      noise.heading_rad_per_sqrt_s * noise.heading_rad_per_sqrt_s * dt + min_rad2;
  return m;
}

}  // namespace wisp::pdr
