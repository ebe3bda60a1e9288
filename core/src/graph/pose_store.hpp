#pragma once
// Pose nodes keyed by time, with the memory Ceres optimises in place. A node never moves once
// created (std::map), so parameter-block pointers stay valid for the life of the estimator.
#include <array>
#include <cstddef>
#include <map>
#include <vector>

#include "wisp/estimate.hpp"
#include "wisp/geometry.hpp"

namespace wisp {

struct PoseNode {
  double t = 0;
  /// se2: [x y θ] (one block). se3: [tx ty tz | qx qy qz qw] (two blocks: x, x + 3).
  std::array<double, 7> x{};
  /// Held constant in the problem (sliding window).
  bool frozen = false;
  /// Indices of the factors that touch this node, ascending.
  std::vector<size_t> factors;

  /// The position block's first values: [x y] of the se2 block, or the se3 translation.
  double* position() { return x.data(); }
  const double* position() const { return x.data(); }
};

class PoseStore {
 public:
  explicit PoseStore(bool se3) : se3_(se3) {}

  bool se3() const { return se3_; }
  bool empty() const { return nodes_.empty(); }
  size_t size() const { return nodes_.size(); }

  /// The node at time t, created with `value` unless one already exists there.
  PoseNode& insert(double t, const Pose3& value);
  PoseNode* find(double t);
  /// The node nearest in time (the earlier one on a tie), nullptr when empty.
  PoseNode* nearest(double t);
  const PoseNode* nearest(double t) const;
  PoseNode* newest() { return empty() ? nullptr : &nodes_.rbegin()->second; }
  const PoseNode* newest() const { return empty() ? nullptr : &nodes_.rbegin()->second; }

  Pose3 pose(const PoseNode& node) const;
  void set_pose(PoseNode& node, const Pose3& value) const;
  /// Parameter blocks of a node (one for se2, translation and quaternion for se3). Mutable
  /// pointers even from a const node: Ceres identifies blocks by them.
  std::vector<double*> blocks(const PoseNode& node) const;
  static constexpr int kSe2Size = 3;

  /// Interpolated pose: linear in translation, slerp in rotation, clamped to the ends.
  Pose3 interpolate(double t) const;
  Trajectory trajectory() const;
  /// After a solve, for the variable nodes from time t_from on: wraps se2 headings to
  /// [-π, π] (every factor is wrap-invariant) and re-normalises se3 quaternions.
  void tidy(double t_from);

  std::map<double, PoseNode>& nodes() { return nodes_; }
  const std::map<double, PoseNode>& nodes() const { return nodes_; }

 private:
  bool se3_;
  std::map<double, PoseNode> nodes_;
};

}  // namespace wisp
