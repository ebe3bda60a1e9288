#include "graph/pose_store.hpp"

#include <cmath>
#include <iterator>

namespace wisp {

PoseNode& PoseStore::insert(double t, const Pose3& value) {
  auto [it, inserted] = nodes_.try_emplace(t);
  if (inserted) {
    it->second.t = t;
    set_pose(it->second, value);
  }
  return it->second;
}

PoseNode* PoseStore::find(double t) {
  auto it = nodes_.find(t);
  return it == nodes_.end() ? nullptr : &it->second;
}

const PoseNode* PoseStore::nearest(double t) const {
  if (nodes_.empty()) return nullptr;
  auto hi = nodes_.lower_bound(t);
  if (hi == nodes_.end()) return &std::prev(hi)->second;
  if (hi == nodes_.begin()) return &hi->second;
  auto lo = std::prev(hi);
  return (t - lo->first <= hi->first - t) ? &lo->second : &hi->second;
}

PoseNode* PoseStore::nearest(double t) {
  return const_cast<PoseNode*>(static_cast<const PoseStore*>(this)->nearest(t));
}

Pose3 PoseStore::pose(const PoseNode& n) const {
  if (!se3_) return Pose3::from_pose2(Pose2(n.x[0], n.x[1], n.x[2]));
  return Pose3(Eigen::Vector3d(n.x[0], n.x[1], n.x[2]),
               Eigen::Quaterniond(n.x[6], n.x[3], n.x[4], n.x[5]));
}

void PoseStore::set_pose(PoseNode& n, const Pose3& value) const {
  if (!se3_) {
    const Pose2 p = value.to_pose2();
    n.x = {p.x, p.y, p.theta, 0, 0, 0, 0};
    return;
  }
  const Eigen::Quaterniond q = value.q.normalized();
  n.x = {value.t.x(), value.t.y(), value.t.z(), q.x(), q.y(), q.z(), q.w()};
}

std::vector<double*> PoseStore::blocks(const PoseNode& n) const {
  double* x = const_cast<double*>(n.x.data());
  if (!se3_) return {x};
  return {x, x + 3};
}

Pose3 PoseStore::interpolate(double t) const {
  if (nodes_.empty()) return Pose3();
  auto hi = nodes_.lower_bound(t);
  if (hi == nodes_.end()) return pose(std::prev(hi)->second);
  if (hi == nodes_.begin() || hi->first == t) return pose(hi->second);
  auto lo = std::prev(hi);
  const double s = (t - lo->first) / (hi->first - lo->first);
  const Pose3 a = pose(lo->second), b = pose(hi->second);
  return Pose3(a.t + s * (b.t - a.t), a.q.slerp(s, b.q));
}

Trajectory PoseStore::trajectory() const {
  Trajectory out;
  out.reserve(nodes_.size());
  for (const auto& [t, n] : nodes_) out.push_back({t, pose(n)});
  return out;
}

void PoseStore::tidy(double t_from) {
  for (auto it = nodes_.lower_bound(t_from); it != nodes_.end(); ++it) {
    PoseNode& n = it->second;
    if (n.frozen) continue;
    if (!se3_) {
      n.x[2] = wrap_angle(n.x[2]);
    } else {
      Eigen::Map<Eigen::Quaterniond> q(n.x.data() + 3);
      q.normalize();
    }
  }
}

}  // namespace wisp
