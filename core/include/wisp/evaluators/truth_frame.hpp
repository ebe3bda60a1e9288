#pragma once
// Where a front end's planar positions lie in the truth's frame. Positions built from an
// estimator's poses are in the estimator's frame, which starts where the robot starts, not
// where the truth's frame has its origin: scoring moves them by the SE(3) fit of the
// estimated trajectory to the truth that the run's ATE also makes.
#include <Eigen/Core>

#include "wisp/estimate.hpp"
#include "wisp/evaluation.hpp"
#include "wisp/evaluators/planar_truth.hpp"

namespace wisp {

class TruthFrame {
 public:
  /// The identity: positions already in the truth's frame.
  TruthFrame() = default;
  /// The fit of `estimated` to `truth` (poses matched within max_dt_s); the identity when
  /// there is no truth, fewer than 3 estimated poses, or too few matched in time.
  static TruthFrame fit(const PlanarTruth& truth, const Trajectory& estimated, double max_dt_s);

  bool aligned() const { return aligned_; }
  /// How far the fit moves the origin, in the plane (metres).
  double offset_m() const { return transform_.translation.head<2>().norm(); }
  /// A position in the truth's frame.
  Eigen::Vector2d apply(const Eigen::Vector2d& p) const;
  /// A position covariance in the truth's frame (rotated as the positions are).
  Eigen::Matrix2d apply_covariance(const Eigen::Matrix2d& c) const;

 private:
  Eigen::Matrix2d rotation() const;

  Similarity3 transform_;
  bool aligned_ = false;
};

}  // namespace wisp
