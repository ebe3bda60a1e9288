#pragma once
// The simulated robot's true motion: turn in place toward the next waypoint, then drive
// straight to it, lap after lap. Deterministic; noise is added by the source, not here.
#include <vector>

#include "wisp/geometry.hpp"

namespace wisp::sim {

struct WaypointPath {
  std::vector<Eigen::Vector2d> waypoints;  ///< visited in order, closing the loop
  double speed_mps = 0.5;
  double turn_rate_rps = 0.5;
  int laps = 1;
};

/// Samples the path every dt seconds, from t = 0 until the last lap ends.
std::vector<Pose2> sample_path(const WaypointPath& path, double dt);

}  // namespace wisp::sim
