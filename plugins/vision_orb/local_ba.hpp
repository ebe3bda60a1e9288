#pragma once
// Local bundle adjustment: the poses of a window of covisible keyframes and every point they
// see, with the other keyframes that see those points held fixed; Huber loss, then the
// observations that stay outliers are removed from the map. Single-threaded, deterministic.
//
// In three steps, so the solve can run on another thread while the tracker goes on: prepare()
// copies out of the map all the solve reads, solve() touches nothing else, apply() writes the
// result back (to a map that may have grown meanwhile: it only grows, ids stay). The three in a
// row are the joined local BA, bit for bit.
#include <map>
#include <set>
#include <vector>

#include "map.hpp"
#include "wisp/residuals/reprojection.hpp"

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

/// A bundle adjustment cut out of the map, with its result once solved.
struct LocalBaJob {
  struct PoseBlock {
    double t[3];
    double q[4];  // x y z w
  };
  struct Observation {
    int point, kf;
    PinholeModel k;
    double u, v, depth, sigma;  // depth <= 0: none (a 2-D residual)
  };
  LocalBaOptions options;
  int kf = -1;  // the keyframe it is around (local BA)
  std::set<int> free_kfs, fixed_kfs, points_in;
  std::map<int, PoseBlock> poses;         // free and fixed keyframes; solved in place
  std::map<int, Eigen::Vector3d> points;  // solved in place
  std::vector<Observation> observations;
  std::vector<char> remove;               // per observation, after solve(): an outlier
  LocalBaResult result;
};

/// The job of a local BA around keyframe `kf` (what local_bundle_adjustment() solves).
LocalBaJob prepare_local_ba(const Map& map, int kf, const std::vector<double>& scales,
                            const LocalBaOptions& o);
/// Solves the job; reads and writes the job only.
void solve(LocalBaJob& job);
/// Writes a solved job into the map (poses, points, outlier observations removed, the
/// points' normals and descriptors updated); its result.
LocalBaResult apply(Map& map, const LocalBaJob& job, const std::vector<double>& scales);

/// Optimises around keyframe `kf`.
LocalBaResult local_bundle_adjustment(Map& map, int kf, const std::vector<double>& scales,
                                      const LocalBaOptions& o);

/// Optimises every keyframe and point except keyframe `fixed_kf` (for tests on toy scenes).
LocalBaResult full_bundle_adjustment(Map& map, int fixed_kf, const std::vector<double>& scales,
                                     const LocalBaOptions& o);

}  // namespace wisp::vision
