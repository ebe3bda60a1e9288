#pragma once
// A plot of the world for people: walls, APs (strong ones larger), beacons, the true path,
// and the hard stretches (dark regions, featureless regions, look-alike decals, occluder paths).
#include <string>
#include <vector>

#include "world.hpp"

namespace wisp::sim {

std::string world_svg(const World& world, const std::vector<Pose2>& path,
                      const std::vector<Eigen::Vector2d>& beacons);

}  // namespace wisp::sim
