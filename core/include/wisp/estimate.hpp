#pragma once
// What estimators answer: poses over time and landmark (access point) estimates.
#include <algorithm>
#include <limits>
#include <string>
#include <vector>

#include "wisp/geometry.hpp"

namespace wisp {

struct StampedPose {
  double t = 0;
  Pose3 pose;
};
using Trajectory = std::vector<StampedPose>;

/// The pose of a time-ordered trajectory nearest in time to t (the later one on a tie),
/// nullptr when it is empty.
inline const StampedPose* nearest_in_time(const Trajectory& trajectory, double t) {
  if (trajectory.empty()) return nullptr;
  auto it = std::lower_bound(trajectory.begin(), trajectory.end(), t,
                             [](const StampedPose& p, double v) { return p.t < v; });
  if (it == trajectory.end()) return &trajectory.back();
  if (it != trajectory.begin() && t - (it - 1)->t < it->t - t) --it;
  return &*it;
}

/// A landmark: an access point (with its path-loss parameters) or a range beacon.
struct LandmarkEstimate {
  std::string id;
  Eigen::Vector3d position = Eigen::Vector3d::Zero();
  /// Position covariance; NaN-filled when the estimator could not compute it.
  Eigen::Matrix3d covariance =
      Eigen::Matrix3d::Constant(std::numeric_limits<double>::quiet_NaN());
  double p0_dbm = std::numeric_limits<double>::quiet_NaN();  ///< P(d0), NaN when not an AP
  double eta = std::numeric_limits<double>::quiet_NaN();     ///< path-loss exponent
  double sigma_db = std::numeric_limits<double>::quiet_NaN();  ///< residual spread of its RSSI
  int observations = 0;
};

}  // namespace wisp
