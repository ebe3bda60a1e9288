#pragma once
// Odometry emulated from a walk's ground truth: ILC walks carry waypoints but no odometry, so
// the walker's pose is interpolated (heading = direction of the waypoint segment), and each
// true increment between two sample times is corrupted like a wheel encoder's (random walks
// in distance and heading) and integrated.
#include <random>
#include <vector>

#include "path_file.hpp"
#include "wisp/geometry.hpp"

namespace wisp::ilc {

/// Noise of the emulated odometry (all random walks: variances grow with motion).
struct OdometryNoise {
  double trans = 0;      ///< m/sqrt(m): distance error after 1 m walked
  double rot = 0;        ///< rad/sqrt(rad): heading error after turning 1 rad
  double rot_per_m = 0;  ///< rad/sqrt(m): heading error after 1 m walked
};

/// The true planar pose at t_ms: position interpolated linearly between the waypoints around
/// it, heading along the segment it lies on (the previous non-degenerate segment's when the
/// walker stands still). False outside the waypoints' span.
bool waypoint_pose(const std::vector<Waypoint>& waypoints, double t_ms, Pose2& pose);

/// Integrates corrupted true increments. The odometry frame starts at the first true pose.
class OdometryEmulator {
 public:
  OdometryEmulator(const OdometryNoise& noise, uint64_t seed) : noise_(noise), rng_(seed) {}
  /// Adds the true motion to `truth` and returns the new odometry pose (the first call
  /// returns `truth` itself).
  const Pose2& step(const Pose2& truth);
  double distance_m() const { return distance_m_; }

 private:
  OdometryNoise noise_;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  bool started_ = false;
  Pose2 last_truth_, odom_;
  double distance_m_ = 0;
};

}  // namespace wisp::ilc
