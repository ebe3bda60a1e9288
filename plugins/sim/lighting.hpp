#pragma once
// What changes over time in the world: the camera's light gain (dark regions and time
// windows) and where the occluders are.
#include <vector>

#include "world.hpp"

namespace wisp::sim {

/// An occluder placed at one moment: a box standing on the floor.
struct PlacedBox {
  Eigen::Vector2d center;
  double yaw = 0;          ///< of its width axis
  Eigen::Vector3d size;    ///< width, depth, height
  Eigen::Vector3d color;
};

/// The camera's light gain at plan position p and time t: the product of the gains of the
/// light regions containing p whose window contains t (1 elsewhere).
double light_gain(const World& world, const Eigen::Vector2d& p, double t);

/// The occluders present at time t, the robot being at `robot`.
std::vector<PlacedBox> occluders_at(const World& world, double t, const Pose2& robot);

/// True when p lies in a featureless region.
bool is_featureless(const World& world, const Eigen::Vector2d& p);

}  // namespace wisp::sim
