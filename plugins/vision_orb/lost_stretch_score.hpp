#pragma once
// Scoring only (with loop.truth_stream): how consistent the motions vision sends for a lost
// stretch are with their covariance. The stretch's planar frame motions are composed (first
// order in the covariance) and, at the end of the run, compared with the true motion over the
// stretch in the body frame of its first pose: the squared Mahalanobis distance (NEES, 3
// degrees of freedom: x, y, yaw) is about 3 when the covariance is right, far below when it
// is overstated, far above when it is overconfident.
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "wisp/geometry.hpp"

namespace wisp::vision {

class LostStretchScore {
 public:
  /// A frame motion of the current stretch from t_from to t_to: planar delta and its
  /// covariance over [x, y, yaw] in the body frame at t_from.
  void add(double t_from, double t_to, const Pose2& delta, const Eigen::Matrix3d& covariance);
  /// The current stretch (if any) ends.
  void end();

  struct Scored {
    std::vector<double> nees, errors_m;  ///< per stretch with truth at both ends
  };
  /// The stretches of at least min_frames frames against the true poses (none: unscored).
  Scored score(const std::function<std::optional<Pose2>(double)>& truth, int min_frames) const;

 private:
  struct Stretch {
    double t0 = 0, t1 = 0;
    Eigen::Vector3d pose = Eigen::Vector3d::Zero();
    Eigen::Matrix3d cov = Eigen::Matrix3d::Zero();
    int frames = 0;
  };
  Stretch current_;
  std::vector<Stretch> done_;
};

}  // namespace wisp::vision
