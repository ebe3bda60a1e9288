#include "lighting.hpp"

#include <cmath>

namespace wisp::sim {

double light_gain(const World& world, const Eigen::Vector2d& p, double t) {
  double gain = 1.0;
  for (const LightRegion& l : world.lights)
    if (l.when.contains(t) && l.box.contains(p)) gain *= l.gain;
  return gain;
}

bool is_featureless(const World& world, const Eigen::Vector2d& p) {
  for (const Box2& b : world.featureless)
    if (b.contains(p)) return true;
  return false;
}

std::vector<PlacedBox> occluders_at(const World& world, double t, const Pose2& robot) {
  std::vector<PlacedBox> out;
  for (const Occluder& o : world.occluders) {
    if (!o.when.contains(t)) continue;
    double length = 0;
    for (size_t i = 0; i + 1 < o.path.size(); ++i) length += (o.path[i + 1] - o.path[i]).norm();
    if (length <= 0) continue;
    // Back and forth along the path, starting at its first point when the window opens.
    const double t0 = std::isfinite(o.when.from_s) ? o.when.from_s : 0.0;
    double s = std::fmod(std::max(0.0, t - t0) * o.speed_mps, 2 * length);
    if (s > length) s = 2 * length - s;
    Eigen::Vector2d p = o.path.back(), dir = o.path.back() - o.path[o.path.size() - 2];
    for (size_t i = 0; i + 1 < o.path.size(); ++i) {
      const Eigen::Vector2d d = o.path[i + 1] - o.path[i];
      const double len = d.norm();
      if (s <= len && len > 0) {
        p = o.path[i] + d * (s / len);
        dir = d;
        break;
      }
      s -= len;
    }
    double yaw = std::atan2(dir.y(), dir.x());
    if (o.robot_frame) {
      const Pose2 world_pose = robot.compose(Pose2(p.x(), p.y(), yaw));
      p = {world_pose.x, world_pose.y};
      yaw = world_pose.theta;
    }
    out.push_back({p, yaw, o.size, o.color});
  }
  return out;
}

}  // namespace wisp::sim
