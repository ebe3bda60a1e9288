#include "graph/factors.hpp"

#include <algorithm>

#include <Eigen/Eigenvalues>
#include <ceres/autodiff_cost_function.h>

#include "wisp/residuals/pose_fix2.hpp"
#include "wisp/residuals/pose_fix3.hpp"
#include "wisp/residuals/priors.hpp"
#include "wisp/residuals/range.hpp"
#include "wisp/residuals/relative_pose2.hpp"
#include "wisp/residuals/relative_pose3.hpp"
#include "wisp/residuals/rssi.hpp"
#include "wisp/residuals/whitening.hpp"

namespace wisp {

const char* to_string(FactorType type) {
  switch (type) {
    case FactorType::kPrior:
      return "prior";
    case FactorType::kRelativePose:
      return "relative_pose";
    case FactorType::kPoseFix:
      return "pose_fix";
    case FactorType::kRssi:
      return "rssi";
    case FactorType::kRange:
      return "range";
    case FactorType::kLoopClosure:
      return "loop_closure";
    case FactorType::kPathLossPrior:
      return "path_loss_prior";
    case FactorType::kModel:
      return "model";
  }
  return "unknown";
}

std::unique_ptr<ceres::LossFunction> make_loss(const LossOptions& o) {
  switch (o.kind) {
    case LossOptions::Kind::kHuber:
      return std::make_unique<ceres::HuberLoss>(o.scale);
    case LossOptions::Kind::kCauchy:
      return std::make_unique<ceres::CauchyLoss>(o.scale);
    default:
      return nullptr;
  }
}

template <int N>
Eigen::Matrix<double, N, N> information_from_covariance(const Eigen::Matrix<double, N, N>& cov) {
  using Mat = Eigen::Matrix<double, N, N>;
  const Mat sym = 0.5 * (cov + cov.transpose());
  Eigen::SelfAdjointEigenSolver<Mat> eig(sym);
  const double floor = std::max(1e-18, 1e-12 * eig.eigenvalues().cwiseAbs().maxCoeff());
  const Eigen::Matrix<double, N, 1> inv = eig.eigenvalues().cwiseMax(floor).cwiseInverse();
  return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}
template Eigen::Matrix3d information_from_covariance<3>(const Eigen::Matrix3d&);
template Matrix6d information_from_covariance<6>(const Matrix6d&);

ceres::CostFunction* make_relative_pose_cost(bool se3, const Pose3& delta,
                                             const Matrix6d& covariance) {
  if (se3) {
    const Matrix6d s = sqrt_information<6>(information_from_covariance<6>(covariance));
    if (!s.allFinite()) return nullptr;
    return new ceres::AutoDiffCostFunction<RelativePose3Residual, 6, 3, 4, 3, 4>(
        new RelativePose3Residual(delta, s));
  }
  const Eigen::Matrix3d s =
      sqrt_information<3>(information_from_covariance<3>(planar_block(covariance)));
  if (!s.allFinite()) return nullptr;
  return new ceres::AutoDiffCostFunction<RelativePose2Residual, 3, 3, 3>(
      new RelativePose2Residual(delta.to_pose2(), s));
}

ceres::CostFunction* make_pose_fix_cost(bool se3, const Pose3& fix, const Matrix6d& information) {
  if (se3) {
    const Matrix6d s = sqrt_information<6>(information);
    if (!s.allFinite()) return nullptr;
    return new ceres::AutoDiffCostFunction<PoseFix3Residual, 6, 3, 4>(new PoseFix3Residual(fix, s));
  }
  const Eigen::Matrix3d s = sqrt_information<3>(planar_block(information));
  if (!s.allFinite()) return nullptr;
  return new ceres::AutoDiffCostFunction<PoseFix2Residual, 3, 3>(
      new PoseFix2Residual(fix.to_pose2(), s));
}

ceres::CostFunction* make_range_cost(bool se3, double range_m, double sigma_m) {
  if (se3) {
    return new ceres::AutoDiffCostFunction<RangeResidual<3>, 1, 3, 3>(
        new RangeResidual<3>(range_m, sigma_m));
  }
  return new ceres::AutoDiffCostFunction<RangeResidual<2>, 1, 3, 2>(
      new RangeResidual<2>(range_m, sigma_m));
}

ceres::CostFunction* make_rssi_cost(bool se3, double rssi_dbm, double sigma_db,
                                    const GraphOptions& o) {
  if (se3) {
    return new ceres::AutoDiffCostFunction<RssiResidual<3>, 1, 3, 3, 2>(
        new RssiResidual<3>(rssi_dbm, sigma_db, o.path_loss.d0_m, o.path_loss_min_distance_m, 0.0));
  }
  return new ceres::AutoDiffCostFunction<RssiResidual<2>, 1, 3, 2, 2>(new RssiResidual<2>(
      rssi_dbm, sigma_db, o.path_loss.d0_m, o.path_loss_min_distance_m, o.ap_height_m));
}

ceres::CostFunction* make_path_loss_prior_cost(const GraphOptions& o) {
  return new ceres::AutoDiffCostFunction<PathLossPriorResidual, 2, 2>(
      new PathLossPriorResidual(o.path_loss.p0_dbm, o.path_loss_p0_prior_sigma_db, o.path_loss.eta,
                                o.path_loss_eta_prior_sigma));
}

double rssi_residual_db(bool se3, double rssi_dbm, const double* robot, const double* ap,
                        const double* path_loss, const GraphOptions& o) {
  // Unit sigma: the functor's whitened residual is then the raw error in dB.
  double r = 0;
  if (se3) {
    RssiResidual<3>(rssi_dbm, 1.0, o.path_loss.d0_m, o.path_loss_min_distance_m, 0.0)(
        robot, ap, path_loss, &r);
  } else {
    RssiResidual<2>(rssi_dbm, 1.0, o.path_loss.d0_m, o.path_loss_min_distance_m, o.ap_height_m)(
        robot, ap, path_loss, &r);
  }
  return r;
}

}  // namespace wisp
