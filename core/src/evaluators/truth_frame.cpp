#include "wisp/evaluators/truth_frame.hpp"

#include "wisp/error.hpp"

namespace wisp {

TruthFrame TruthFrame::fit(const PlanarTruth& truth, const Trajectory& estimated, double max_dt_s) {
  TruthFrame frame;
  if (truth.empty() || estimated.size() < 3) return frame;
  AteOptions o;
  o.alignment = Alignment::kSE3;
  o.max_time_diff_s = max_dt_s;
  try {
    frame.transform_ = compute_ate(truth.positions(), estimated, o).alignment;
    frame.aligned_ = true;
  } catch (const DataError&) {
    // Too few poses matched in time: positions stay in the estimator's frame.
  }
  return frame;
}

Eigen::Vector2d TruthFrame::apply(const Eigen::Vector2d& p) const {
  if (!aligned_) return p;
  return transform_.apply(Pose3(Eigen::Vector3d(p.x(), p.y(), 0), Eigen::Quaterniond::Identity()))
      .t.head<2>();
}

Eigen::Matrix2d TruthFrame::rotation() const {
  return aligned_ ? Eigen::Matrix2d(transform_.rotation.topLeftCorner<2, 2>())
                  : Eigen::Matrix2d::Identity();
}

Eigen::Matrix2d TruthFrame::apply_covariance(const Eigen::Matrix2d& c) const {
  return rotation() * c * rotation().transpose();
}

}  // namespace wisp
