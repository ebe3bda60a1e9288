#pragma once
// What estimators answer: poses over time and landmark (access point) estimates.
#include <limits>
#include <string>
#include <vector>

#include "wisp/geometry.hpp"
#include "wisp/nearest_in_time.hpp"

namespace wisp {

struct StampedPose {
  double t = 0;
  Pose3 pose;
};
using Trajectory = std::vector<StampedPose>;

/// The pose of a time-ordered trajectory nearest in time to t (the later one on a tie),
/// nullptr when it is empty.
inline const StampedPose* nearest_in_time(const Trajectory& trajectory, double t) {
  return nearest_in_time(trajectory, t, [](const StampedPose& p) { return p.t; }, TimeTie::kLater);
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
