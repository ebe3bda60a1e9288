#pragma once
// Options of the graph backend: one struct with documented defaults, bound to their YAML keys
// once (graph_options.cpp, wisp/option_binding.hpp): the schema and the reading come from it.
#include <optional>
#include <string>

#include "wisp/config.hpp"
#include "wisp/residuals/rssi.hpp"

namespace wisp {

/// A robust loss for one measurement type. `scale` is in units of the whitened residual
/// (standard deviations): Huber is quadratic below it, Cauchy starts to flatten at it.
struct LossOptions {
  enum class Kind { kNone, kHuber, kCauchy };
  Kind kind = Kind::kNone;
  double scale = 1.0;
};

struct GraphOptions {
  enum class PoseType { kSe2, kSe3 };
  enum class Mode { kBatch, kSlidingWindow };

  /// se2: one block [x y θ] a node; se3: translation [3] + quaternion [4] (EigenQuaternion).
  PoseType pose = PoseType::kSe2;
  /// batch keeps every node variable; sliding_window holds nodes older than window_s constant.
  Mode mode = Mode::kBatch;
  /// Length of the sliding window, seconds before the newest node.
  double window_s = 10.0;
  /// Optimise after this many new pose nodes (checked in update()); 0: only at finish().
  /// from_config() defaults it to 1 in sliding_window mode, 10 in batch mode.
  int solve_every = 10;
  /// Ceres iterations per solve.
  int max_iterations = 20;

  /// A new pose node is created when the motion composed since the last node reaches any of
  /// these (or when another measurement needs a node after the last one).
  double keyframe_min_translation_m = 0.25;
  double keyframe_min_rotation_rad = 0.2;
  double keyframe_max_interval_s = 1.0;

  /// Prior on the first node (gauge). Applied at identity when odometry creates the first node;
  /// when a PoseFix does, only on the directions the fix leaves unconstrained.
  double prior_sigma_xy_m = 1e-3;       ///< also z in SE(3)
  double prior_sigma_theta_rad = 1e-3;  ///< every rotation axis in SE(3)

  LossOptions loss_relative_pose{LossOptions::Kind::kNone, 1.0};
  LossOptions loss_pose_fix{LossOptions::Kind::kHuber, 3.0};
  LossOptions loss_rssi{LossOptions::Kind::kHuber, 3.0};
  LossOptions loss_range{LossOptions::Kind::kHuber, 3.0};
  LossOptions loss_loop_closure{LossOptions::Kind::kCauchy, 2.0};

  /// A landmark's readings are buffered until this many, taken from positions whose bounding
  /// box diagonal is at least min_baseline_m, let trilateration fix it with a dilution of
  /// precision (position σ / range σ) of at most max_init_dop.
  int landmark_min_observations = 5;
  double landmark_min_baseline_m = 1.0;
  /// Reading positions must also spread this much (standard deviation) across their main
  /// direction, or a landmark could start at its mirror image.
  double landmark_min_spread_m = 1.0;
  double landmark_max_init_dop = 3.0;
  /// With this many readings buffered and the geometry still poor, the landmark is initialised
  /// at the best-effort least-squares point anyway (0: wait forever).
  int landmark_max_buffered = 0;

  /// Global path-loss model: the value of every AP when not estimated, the prior mean when so.
  PathLoss path_loss{};
  /// Estimate [P(d0), η] per AP (with a prior toward path_loss) instead of holding them fixed.
  bool path_loss_estimate = false;
  double path_loss_p0_prior_sigma_db = 5.0;
  double path_loss_eta_prior_sigma = 0.5;
  /// Distances below this are clamped by the RSSI model (see RssiResidual).
  double path_loss_min_distance_m = 0.5;
  /// 2-D only: the APs' height above the receiver's plane.
  double ap_height_m = 0.0;

  /// Known landmarks (wisp/landmark_map.hpp), held constant: localisation on a given map. An
  /// entry with a path loss is an AP (its P(d0), η fixed too), one without a beacon.
  std::optional<std::string> map_file;

  /// Ceres threads (solver, covariance, evaluation). 1 keeps runs bit-identical.
  int threads = 1;
  /// DENSE_SVD covariance fallback only when the problem's tangent size is at most this.
  int covariance_max_dense_size = 1500;

  static Schema schema();
  /// Reads a Config validated against schema().
  static GraphOptions from_config(const Config& config);
};

}  // namespace wisp
