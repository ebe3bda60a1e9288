#include "wisp/evaluators/planar_truth.hpp"

namespace wisp {

const PlanarTruth::Sample* PlanarTruth::nearest(double t) const {
  return nearest_in_time_within(samples_, t, max_dt_s_, [](const Sample& s) { return s.t; }, tie_);
}

std::optional<Pose2> PlanarTruth::pose_at(double t) const {
  if (const Sample* s = nearest(t)) return s->pose;
  return std::nullopt;
}

std::optional<Eigen::Vector2d> PlanarTruth::position_at(double t) const {
  if (const Sample* s = nearest(t)) return Eigen::Vector2d(s->pose.x, s->pose.y);
  return std::nullopt;
}

Trajectory PlanarTruth::positions() const {
  Trajectory out;
  out.reserve(samples_.size());
  for (const Sample& s : samples_)
    out.push_back({s.t, Pose3(Eigen::Vector3d(s.pose.x, s.pose.y, 0), Eigen::Quaterniond::Identity())});
  return out;
}

}  // namespace wisp
