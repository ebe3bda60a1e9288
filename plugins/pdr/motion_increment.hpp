#pragma once
// The dead-reckoned motion since the last emitted measurement, and its covariance, built step
// by step in the world frame of the PDR and handed out in the frame of the pose it starts at.
#include <Eigen/Core>

#include "wisp/measurement.hpp"

namespace wisp::pdr {

/// Noise of one step and of the heading between steps.
struct StepNoise {
  /// Standard deviation of a stride, as a fraction of its length.
  double stride_fraction = 0.2;
  /// Standard deviation of a step's direction about the walking heading, rad (body sway).
  double direction_rad = 0.05;
  /// Random walk of the heading, rad per sqrt(s) (gyroscope and rotation-vector drift).
  double heading_rad_per_sqrt_s = 0.04;
  /// Floors of one increment's standard deviations, so a still walker's covariance stays
  /// invertible.
  double min_sigma_m = 0.01, min_sigma_rad = 0.001;
};

class MotionIncrement {
 public:
  /// Starts a new increment at a pose of the PDR's own frame.
  void restart(double t, const Eigen::Vector3d& pose_xy_heading);
  /// A step of `length` m in direction `heading` rad (world frame).
  void add_step(double length, double heading, const StepNoise& noise);
  /// Extra isotropic position variance, m² (motion the steps did not explain).
  void add_position_variance(double variance_m2) { world_xy_ += variance_m2 * Eigen::Matrix2d::Identity(); }
  /// The relative pose from the start to `pose_xy_heading` at t.
  RelativePose finish(double t, const Eigen::Vector3d& pose_xy_heading, const StepNoise& noise) const;

  double t_start() const { return t_start_; }
  int steps() const { return steps_; }

 private:
  double t_start_ = 0;
  Eigen::Vector3d start_ = Eigen::Vector3d::Zero();
  Eigen::Matrix2d world_xy_ = Eigen::Matrix2d::Zero();
  int steps_ = 0;
};

}  // namespace wisp::pdr
