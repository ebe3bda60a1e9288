#pragma once
// Local bundle adjustment: the poses of a window of covisible keyframes and every point they
// see, with the other keyframes that see those points held fixed; Huber loss, then the
// observations that stay outliers are removed from the map. Single-threaded, deterministic.
#include <vector>

#include "map.hpp"

namespace wisp::vision {

struct LocalBaOptions {
  int window = 10;          ///< keyframes optimised: the newest and its best covisible ones
  int iterations = 5;       ///< per pass (two passes, outliers dropped in between)
  double bf = 40.0;         ///< as PoseOptimizerOptions::bf
  double chi2_mono = 5.991;
  double chi2_rgbd = 7.815;
};

struct LocalBaResult {
  int keyframes = 0, fixed = 0, points = 0, observations = 0, removed = 0;
};

/// Optimises around keyframe `kf`.
LocalBaResult local_bundle_adjustment(Map& map, int kf, const std::vector<double>& scales,
                                      const LocalBaOptions& o);

/// Optimises every keyframe and point except keyframe `fixed_kf` (for tests on toy scenes).
LocalBaResult full_bundle_adjustment(Map& map, int fixed_kf, const std::vector<double>& scales,
                                     const LocalBaOptions& o);

}  // namespace wisp::vision
