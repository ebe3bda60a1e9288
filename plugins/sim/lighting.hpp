#pragma once
// What changes over time in the world: the camera's light gain (dark regions and time
// windows) and where the occluders are.
#include <functional>
#include <vector>

#include "world.hpp"
#include "wisp/source.hpp"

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

/// The stretches of a drive through `world` along `pose_at` (0..end_s) where the robot is in a
/// hard place for a camera: "dark" (light gain below 0.2), "featureless", "occluded" (an
/// occluder present), "look-alike" (inside a decal whose texture another decal wears).
/// Sampled every `step_s`; each label's runs merged into spans.
std::vector<MarkedSpan> hard_stretches(const World& world, const std::function<Pose2(double)>& pose_at,
                                       double end_s, double step_s = 0.1);

}  // namespace wisp::sim
