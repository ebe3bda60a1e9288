#pragma once
// A ground-truth stream kept for scoring a front end's output (fixes, baselines, loop
// closures, lost stretches): its planar poses by time, looked up nearest in time.
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "wisp/estimate.hpp"
#include "wisp/geometry.hpp"
#include "wisp/nearest_in_time.hpp"

namespace wisp {

/// A planar position at a time: a fix, a baseline's estimate.
struct StampedPosition2 {
  double t = 0;
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
};

class PlanarTruth {
 public:
  /// A sample answers for times at most `max_dt_s` from its own; `tie` says which of two
  /// equally near samples answers.
  PlanarTruth(double max_dt_s, TimeTie tie) : max_dt_s_(max_dt_s), tie_(tie) {}

  /// A truth pose, in time order.
  void add(double t, const Pose3& pose) { samples_.push_back({t, pose.to_pose2()}); }
  bool empty() const { return samples_.empty(); }

  /// The planar truth pose nearest in time to t; none beyond max_dt_s.
  std::optional<Pose2> pose_at(double t) const;
  /// Its position.
  std::optional<Eigen::Vector2d> position_at(double t) const;
  /// The truth as a trajectory of positions (identity orientations), for an alignment fit.
  Trajectory positions() const;

 private:
  struct Sample {
    double t;
    Pose2 pose;
  };
  const Sample* nearest(double t) const;

  double max_dt_s_;
  TimeTie tie_;
  std::vector<Sample> samples_;
};

}  // namespace wisp
