#pragma once
// Pose from scratch: descriptor matches of a frame against a keyframe's map points, then
// PnP-RANSAC (OpenCV, EPnP minimal sets) and motion-only refinement of the inliers. Used when
// projection search fails (fallback against the last keyframe) and to relocalise when lost.
#include "map.hpp"
#include "matcher.hpp"
#include "pose_optimizer.hpp"

namespace wisp::vision {

struct PnpOptions {
  int min_matches = 15;        ///< descriptor matches needed to try
  int min_inliers = 15;        ///< inliers after refinement needed to accept
  int iterations = 200;        ///< RANSAC iterations
  double threshold_px = 4.0;   ///< RANSAC reprojection threshold
  double ratio = 0.75;         ///< ratio test of the brute-force matches
};

/// On success sets f.T_wc and f's matches to the inliers and returns their number; else 0 and
/// leaves f unmatched.
int pnp_against_keyframe(Frame& f, const KeyFrame& kf, const Map& map, const std::vector<double>& scales,
                         const MatcherOptions& mo, const PnpOptions& o, const PoseOptimizerOptions& po,
                         uint64_t seed, PoseResult* result);

}  // namespace wisp::vision
