#pragma once
// Wheel odometry: the true increments between ticks, corrupted like a wheel encoder (random
// walks in distance and heading, plus systematic bias) and integrated.
#include <random>

#include "wisp/geometry.hpp"

namespace wisp::sim {

struct OdometryNoise {
  double noise_trans = 0.02;      ///< m/sqrt(m): distance random walk
  double noise_rot = 0.02;        ///< rad/sqrt(rad): heading random walk per angle turned
  double noise_rot_per_m = 0.005; ///< rad/sqrt(m): heading random walk per metre driven
  double scale_bias = 0;          ///< fractional distance error (0.01: reports 1% too far)
  double yaw_bias_per_m = 0;      ///< rad/m: heading drift (unequal wheel radii)
};

class OdometryModel {
 public:
  OdometryModel(const OdometryNoise& noise, const Pose2& start) : noise_(noise), pose_(start) {}
  /// Adds the true motion from `from` to `to`; returns the new odometry pose.
  const Pose2& step(const Pose2& from, const Pose2& to, std::mt19937_64& rng);
  const Pose2& pose() const { return pose_; }
  double distance_m() const { return distance_m_; }

 private:
  OdometryNoise noise_;
  Pose2 pose_;
  double distance_m_ = 0;
  std::normal_distribution<double> gauss_{0.0, 1.0};
};

}  // namespace wisp::sim
