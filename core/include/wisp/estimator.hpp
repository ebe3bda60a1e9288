#pragma once
// Estimator plugins (backends) consume measurements in time order and own the state.
#include <limits>
#include <optional>
#include <vector>

#include "wisp/estimate.hpp"
#include "wisp/measurement.hpp"
#include "wisp/plugin.hpp"

namespace wisp {

class Estimator : public Plugin {
 public:
  PluginKind kind() const final { return PluginKind::kEstimator; }
  /// Adds one measurement. Measurements arrive ordered by measurement_time().
  virtual void add(const Measurement& measurement) = 0;
  /// Called after the measurements of one sample were added: a place to optimise.
  virtual void update() {}
  /// Called once after the last measurement: final (e.g. batch) optimisation.
  virtual void finish() {}

  /// The most recent pose estimate, nullopt before the first.
  virtual std::optional<StampedPose> latest_pose() const = 0;
  /// The estimated pose at time t (nearest state in time, or interpolated), nullopt if none.
  virtual std::optional<Pose3> pose_at(double t) const = 0;
  /// Every pose the estimator keeps, in time order, as currently estimated.
  virtual Trajectory trajectory() const = 0;
  /// Landmark (AP, beacon) estimates.
  virtual std::vector<LandmarkEstimate> landmarks() const { return {}; }
  /// Smallest eigenvalue of the information matrix of the current pose (degeneracy), NaN when
  /// the estimator does not compute it.
  virtual double smallest_eigenvalue() const { return std::numeric_limits<double>::quiet_NaN(); }
};

/// An estimator with no state, for driving a sensor outside a run (tests, benchmarks): the
/// sensor may read it, it never knows a pose.
class NoEstimator final : public Estimator {
 public:
  void add(const Measurement&) override {}
  std::optional<StampedPose> latest_pose() const override { return std::nullopt; }
  std::optional<Pose3> pose_at(double) const override { return std::nullopt; }
  Trajectory trajectory() const override { return {}; }
};

}  // namespace wisp
