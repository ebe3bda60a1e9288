#pragma once
// The pose of every tracked frame as soon as its sample is processed, for ros_publisher. An
// estimator like the graph keeps only keyframes as nodes, so its latest_pose() moves once per
// keyframe; between them the frame's pose is the last one known composed with the motion the
// tracker measured since (the RelativePose it emitted for this frame). At a keyframe, or with
// an estimator that has a pose at every update (the EKF), the estimator's own pose is taken.
//
// Header-only and free of ROS so it can be tested with the real estimators.
#include <optional>
#include <string>
#include <vector>

#include "wisp/estimator.hpp"
#include "wisp/measurement.hpp"

namespace wisp::ros1 {

class FramePoses {
 public:
  /// `sensor`: the instance whose RelativePoses are chained (empty: the first one heard).
  explicit FramePoses(std::string sensor = "") : sensor_(std::move(sensor)) {}

  /// A measurement some sensor produced (Sensor::observe).
  void observe(const std::string& from, const Measurement& m) {
    const auto* r = std::get_if<RelativePose>(&m);
    if (!r) return;
    if (sensor_.empty()) sensor_ = from;
    if (from == sensor_) motions_.push_back(*r);
  }

  /// The pose at `t` (a sample's time, after the estimator's update), when one is known.
  std::optional<StampedPose> at(double t, const Estimator& estimator) {
    const auto latest = estimator.latest_pose();
    if (latest && latest->t == t) {
      last_ = *latest;
    } else {
      for (const RelativePose& r : motions_) {
        if (r.t_to > t) continue;
        std::optional<Pose3> base;
        if (last_ && last_->t == r.t_from)
          base = last_->pose;
        else if (latest && latest->t == r.t_from)
          base = latest->pose;
        else
          base = estimator.pose_at(r.t_from);
        if (base) last_ = StampedPose{r.t_to, base->compose(r.delta)};
      }
    }
    motions_.clear();
    if (last_ && last_->t == t) return last_;
    return std::nullopt;
  }

 private:
  std::string sensor_;
  std::vector<RelativePose> motions_;  // this sample's, kept (capacity reused) between samples
  std::optional<StampedPose> last_;
};

}  // namespace wisp::ros1
