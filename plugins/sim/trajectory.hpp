#pragma once
// The simulated robot's true motion: turn in place toward the next waypoint, then drive
// straight to it, lap after lap. Deterministic; noise is added by the odometry model.
#include <vector>

#include "wisp/geometry.hpp"

namespace wisp::sim {

struct WaypointPath {
  std::vector<Eigen::Vector2d> waypoints;  ///< visited in order, closing the loop
  double speed_mps = 0.5;
  double turn_rate_rps = 0.5;
  int laps = 1;
};

/// The path as a sequence of constant-turn and constant-drive segments: the true pose at any
/// time (camera frames and WiFi scans fall between odometry ticks).
class PathModel {
 public:
  explicit PathModel(const WaypointPath& path);
  /// Pose at time t (clamped to [0, duration()]).
  Pose2 at(double t) const;
  double duration() const { return duration_; }

 private:
  struct Segment {
    Pose2 start;
    double t0, duration;
    double v, w;  // forward speed, turn rate
  };
  static Pose2 along(const Segment& seg, double tau);
  std::vector<Segment> segments_;
  double duration_ = 0;
};

/// Samples the path every dt seconds, from t = 0 until the last lap ends.
std::vector<Pose2> sample_path(const WaypointPath& path, double dt);

}  // namespace wisp::sim
