#include "trajectory.hpp"

#include <cmath>

namespace wisp::sim {

std::vector<Pose2> sample_path(const WaypointPath& path, double dt) {
  // Build the motion as segments of constant turn or constant drive, then sample them.
  struct Segment {
    Pose2 start;
    double duration;
    double v, w;  // forward speed, turn rate
  };
  std::vector<Segment> segments;
  const auto& wp = path.waypoints;
  Pose2 pose(wp[0].x(), wp[0].y(), 0.0);
  {
    const Eigen::Vector2d d = wp[1 % wp.size()] - wp[0];
    pose.theta = std::atan2(d.y(), d.x());
  }
  for (int lap = 0; lap < path.laps; ++lap) {
    for (size_t i = 0; i < wp.size(); ++i) {
      const Eigen::Vector2d target = wp[(i + 1) % wp.size()];
      const Eigen::Vector2d d = target - Eigen::Vector2d(pose.x, pose.y);
      const double heading = std::atan2(d.y(), d.x());
      const double turn = wrap_angle(heading - pose.theta);
      if (std::abs(turn) > 1e-9) {
        const double w = turn > 0 ? path.turn_rate_rps : -path.turn_rate_rps;
        segments.push_back({pose, std::abs(turn) / path.turn_rate_rps, 0.0, w});
        pose.theta = wrap_angle(pose.theta + turn);
      }
      const double length = d.norm();
      if (length > 1e-9) {
        segments.push_back({pose, length / path.speed_mps, path.speed_mps, 0.0});
        pose.x = target.x();
        pose.y = target.y();
      }
    }
  }
  std::vector<Pose2> out;
  double seg_t0 = 0.0;
  size_t s = 0;
  for (long k = 0; s < segments.size();) {
    const double t = k * dt;  // not accumulated: no drift of the sample times
    const Segment& seg = segments[s];
    const double tau = t - seg_t0;
    if (tau > seg.duration + 1e-12) {
      seg_t0 += seg.duration;
      ++s;
      continue;
    }
    const double th = seg.start.theta + seg.w * tau;
    out.emplace_back(seg.start.x + seg.v * tau * std::cos(seg.start.theta),
                     seg.start.y + seg.v * tau * std::sin(seg.start.theta), wrap_angle(th));
    ++k;
  }
  return out;
}

}  // namespace wisp::sim
