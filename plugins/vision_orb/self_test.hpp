#pragma once
// Checks of the solvers on synthetic scenes with a known answer, run by the plugin when the
// config asks (`self_test`), so tests reach them through the plugin ABI alone.
#include "wisp/plugin.hpp"

namespace wisp::vision {

/// Motion-only optimisation and PnP-RANSAC on 200 noisy synthetic points seen from a known
/// pose (30 % outliers), from a perturbed start: pose errors in metrics.
Metrics self_test_pose(uint64_t seed);
/// Bundle adjustment of a toy scene (4 keyframes, 300 points) with perturbed poses and points.
Metrics self_test_ba(uint64_t seed);

}  // namespace wisp::vision
