#pragma once
// The factor-graph backend ("graph"): a persistent Ceres problem over pose nodes, landmarks
// (range beacons, APs) and per-AP path loss, updated incrementally as measurements arrive.
//
// Nodes. Pose nodes are keyed by time. Consecutive RelativePose measurements are composed into
// one pending motion (covariance propagated with the adjoint, see MotionAccumulator); a new
// node is created when the keyframe thresholds trip, or when another measurement refers to a
// time nearer the end of the pending motion than to any existing node (the node is then
// placed at the latest odometry time, and the measurement attaches to it: the attachment error
// is below one odometry period). Every other measurement attaches to the node nearest in time.
// Without odometry, a PoseFix creates its own node (initial value = the fix), as it does when
// odometry has stalled for more than two periods before it. A RelativePose starting inside
// the chain (a second odometry source) becomes a factor between the nodes nearest its ends;
// one starting after a gap continues the chain as if there were none (metric odometry_gaps).
//
// Gauge. The first node gets a prior (prior.sigma_*): at identity when odometry creates it;
// when a PoseFix does, only along the directions the fix leaves unconstrained.
//
// Landmarks. Readings of a new landmark are buffered until they fix it (see landmark_init.hpp);
// then its position block, its path-loss block ([P(d0), η], held constant unless
// path_loss.estimate, when a prior toward the global model is added) and all buffered factors
// enter the problem.
//
// Solving. The problem is never rebuilt: new factors are added, the solver warm-starts from
// the current values. Sliding-window mode holds nodes older than window_s before the newest
// constant: a fixed-lag smoother by conditioning on the old estimates, not marginalisation
// (their uncertainty is forgotten, so the estimate is over-confident about old poses); factors
// whose blocks are all constant are removed to keep the problem small (range and RSSI factors
// of frozen nodes stay: they still inform the landmarks). finish() solves with at least 100
// iterations, for runs that only solve at the end. Variables and factors
// are added in measurement order and iterated in ordered containers, so with threads = 1 the
// same input gives bit-identical output. A solve Ceres reports as unusable (or that produces a
// non-finite value) is undone and counted as failed.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "graph/graph_options.hpp"
#include "wisp/estimator.hpp"
#include "wisp/plugin.hpp"

namespace wisp {

class GraphEstimator : public Estimator {
 public:
  static Schema schema();
  explicit GraphEstimator(const Config& config);
  explicit GraphEstimator(const GraphOptions& options);
  ~GraphEstimator() override;
  GraphEstimator(const GraphEstimator&) = delete;
  GraphEstimator& operator=(const GraphEstimator&) = delete;

  void add(const Measurement& measurement) override;
  /// Solves when solve_every new nodes have been added since the last solve.
  void update() override;
  /// Turns the pending odometry into a last node, solves, and computes landmark covariances.
  void finish() override;

  /// The newest node.
  std::optional<StampedPose> latest_pose() const override;
  /// Interpolated between the neighbouring nodes (slerp), clamped to the first/last node.
  std::optional<Pose3> pose_at(double t) const override;
  Trajectory trajectory() const override;
  /// Initialised landmarks, ordered by id (beacons and APs). The covariance is the one of the
  /// last compute_covariances() (finish() runs it), NaN before or if it failed. In se2, an AP's
  /// z is ap_height_m (beacons: 0) and the z row/column of the covariance is 0.
  std::vector<LandmarkEstimate> landmarks() const override;
  /// Conditional information of the newest node: smallest eigenvalue of JᵀJ over its blocks
  /// (tangent space), the other variables held at their estimates. NaN before the first node.
  double smallest_eigenvalue() const override;
  Metrics metrics() const override;

  /// The same for any set of parameter blocks (see pose_blocks(), landmark_block()).
  double smallest_eigenvalue(const std::vector<double*>& blocks) const;
  /// Parameter blocks of the node nearest t (empty when there is none).
  std::vector<double*> pose_blocks(double t) const;
  /// Position block of an initialised landmark (nullptr otherwise).
  double* landmark_block(const std::string& id) const;

  /// Optimises now. False when the solve failed (the previous values are kept).
  bool solve();
  /// Marginal covariances of every landmark position (see information.hpp for the fallback).
  void compute_covariances();

  const GraphOptions& options() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The descriptor the runtime registers as the built-in estimator "graph".
const PluginDescriptor& graph_estimator_descriptor();

}  // namespace wisp
