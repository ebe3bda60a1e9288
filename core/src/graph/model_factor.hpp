#pragma once
// A plugin's PoseResidualModel (wisp/pose_residual.hpp) as a Ceres cost on the graph's pose
// nodes: the node blocks are turned into the model's 7-number poses and the model's Jacobians
// carried back through that conversion (se3: translation and quaternion blocks as they are;
// se2: [x y θ] to (x, y, 0) and a rotation about z).
#include <memory>

#include <ceres/cost_function.h>

#include "wisp/pose_residual.hpp"

namespace wisp {

/// nullptr when the model is missing or has no residuals or poses; the caller counts a drop.
ceres::CostFunction* make_model_cost(bool se3, std::shared_ptr<const PoseResidualModel> model);

}  // namespace wisp
