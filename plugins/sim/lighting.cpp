#include "lighting.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <optional>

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

std::vector<MarkedSpan> hard_stretches(const World& world, const std::function<Pose2(double)>& pose_at,
                                       double end_s, double step_s) {
  std::map<int, int> decals_per_texture;
  for (const Decal& d : world.decals) ++decals_per_texture[d.texture];
  const char* labels[] = {"dark", "featureless", "occluded", "look-alike"};
  std::vector<MarkedSpan> out;
  std::optional<double> open[4];
  const auto n = static_cast<long>(std::floor(end_s / step_s + 1e-9));
  for (long i = 0; i <= n + 1; ++i) {
    const double t = std::min(static_cast<double>(i) * step_s, end_s);
    bool in[4] = {false, false, false, false};
    if (i <= n) {
      const Pose2 pose = pose_at(t);
      const Eigen::Vector2d p(pose.x, pose.y);
      in[0] = light_gain(world, p, t) < 0.2;
      in[1] = is_featureless(world, p);
      in[2] = !occluders_at(world, t, pose).empty();
      for (const Decal& d : world.decals)
        in[3] = in[3] || (decals_per_texture[d.texture] > 1 && d.box.contains(p));
    }
    for (int k = 0; k < 4; ++k) {
      if (in[k] && !open[k]) open[k] = t;
      if (!in[k] && open[k]) {
        out.push_back({*open[k], t, labels[k]});
        open[k].reset();
      }
    }
  }
  std::sort(out.begin(), out.end(), [](const MarkedSpan& a, const MarkedSpan& b) { return a.from_s < b.from_s; });
  return out;
}

}  // namespace wisp::sim
