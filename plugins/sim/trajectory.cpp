#include "trajectory.hpp"

#include <algorithm>
#include <cmath>

namespace wisp::sim {

PathModel::PathModel(const WaypointPath& path) {
  const auto& wp = path.waypoints;
  Pose2 pose(wp[0].x(), wp[0].y(), 0.0);
  {
    const Eigen::Vector2d d = wp[1 % wp.size()] - wp[0];
    pose.theta = std::atan2(d.y(), d.x());
  }
  double t0 = 0;
  for (int lap = 0; lap < path.laps; ++lap) {
    for (size_t i = 0; i < wp.size(); ++i) {
      const Eigen::Vector2d target = wp[(i + 1) % wp.size()];
      const Eigen::Vector2d d = target - Eigen::Vector2d(pose.x, pose.y);
      const double heading = std::atan2(d.y(), d.x());
      const double turn = wrap_angle(heading - pose.theta);
      if (std::abs(turn) > 1e-9) {
        const double w = turn > 0 ? path.turn_rate_rps : -path.turn_rate_rps;
        segments_.push_back({pose, t0, std::abs(turn) / path.turn_rate_rps, 0.0, w});
        t0 += segments_.back().duration;
        pose.theta = wrap_angle(pose.theta + turn);
      }
      const double length = d.norm();
      if (length > 1e-9) {
        segments_.push_back({pose, t0, length / path.speed_mps, path.speed_mps, 0.0});
        t0 += segments_.back().duration;
        pose.x = target.x();
        pose.y = target.y();
      }
    }
  }
  if (segments_.empty()) segments_.push_back({pose, 0.0, 0.0, 0.0, 0.0});
  duration_ = t0;
}

Pose2 PathModel::along(const Segment& seg, double tau) {
  const double th = seg.start.theta + seg.w * tau;
  return {seg.start.x + seg.v * tau * std::cos(seg.start.theta),
          seg.start.y + seg.v * tau * std::sin(seg.start.theta), wrap_angle(th)};
}

Pose2 PathModel::at(double t) const {
  t = std::clamp(t, 0.0, duration_);
  auto it = std::upper_bound(segments_.begin(), segments_.end(), t,
                             [](double v, const Segment& s) { return v < s.t0; });
  const Segment& seg = it == segments_.begin() ? segments_.front() : *(it - 1);
  return along(seg, std::min(t - seg.t0, seg.duration));
}

std::vector<Pose2> sample_path(const WaypointPath& path, double dt) {
  // Walks the segments in order (not by search) so sample times never drift: t = k * dt.
  const PathModel model(path);
  std::vector<Pose2> out;
  const long n = static_cast<long>(std::floor(model.duration() / dt + 1e-9));
  out.reserve(n + 1);
  for (long k = 0; k <= n; ++k) out.push_back(model.at(k * dt));
  return out;
}

}  // namespace wisp::sim
