#include "pose_optimizer.hpp"

#include <ceres/autodiff_cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/problem.h>
#include <ceres/rotation.h>
#include <ceres/solver.h>

#include <Eigen/Eigenvalues>
#include <memory>

#include "wisp/residuals/quiet_solve.hpp"
#include "wisp/residuals/reprojection.hpp"

namespace wisp::vision {
namespace {

// A reprojection factor with its world point fixed and the pose as T0 * Exp(δ), δ = [t r]:
// the Jacobian at δ = 0 is then over the tangent wisp's covariances use.
template <typename Residual>
struct PerturbedPose {
  Residual r;
  Eigen::Vector3d p, t0;
  Eigen::Quaterniond q0;

  template <typename T>
  bool operator()(const T* delta, T* residual) const {
    T dq[4];  // ceres order w x y z
    ceres::AngleAxisToQuaternion(delta + 3, dq);
    const Eigen::Quaternion<T> q = q0.cast<T>() * Eigen::Quaternion<T>(dq[0], dq[1], dq[2], dq[3]);
    const Eigen::Matrix<T, 3, 1> t =
        t0.cast<T>() + q0.cast<T>() * Eigen::Matrix<T, 3, 1>(delta[0], delta[1], delta[2]);
    const T tt[3] = {t.x(), t.y(), t.z()};
    const T qq[4] = {q.x(), q.y(), q.z(), q.w()};
    const T pp[3] = {T(p.x()), T(p.y()), T(p.z())};
    return r(tt, qq, pp, residual);
  }
};

// The cost of match i at the linearisation point T0: RGB-D where the keypoint has depth.
std::unique_ptr<ceres::CostFunction> match_cost(const Frame& f, int i, const Eigen::Isometry3d& T0,
                                                const std::vector<double>& scales,
                                                const PoseOptimizerOptions& o) {
  const PinholeModel k{f.k.fx, f.k.fy, f.k.cx, f.k.cy};
  const cv::KeyPoint& kp = f.keypoints[i];
  const double sigma = scales[kp.octave];
  const Eigen::Quaterniond q0(T0.linear());
  if (f.depth[i] > 0) {
    using R = RgbdReprojectionResidual;
    return std::make_unique<ceres::AutoDiffCostFunction<PerturbedPose<R>, 3, 6>>(
        new PerturbedPose<R>{R(k, kp.pt.x, kp.pt.y, f.depth[i], o.bf, sigma), f.xw[i],
                             T0.translation(), q0});
  }
  using R = ReprojectionResidual;
  return std::make_unique<ceres::AutoDiffCostFunction<PerturbedPose<R>, 2, 6>>(
      new PerturbedPose<R>{R(k, kp.pt.x, kp.pt.y, sigma), f.xw[i], T0.translation(), q0});
}

// T ∘ Exp(δ), δ = [t r], re-orthonormalised.
void apply_increment(Eigen::Isometry3d& T, const double* d) {
  const Eigen::Vector3d dr(d[3], d[4], d[5]);
  const double a = dr.norm();
  const Eigen::Matrix3d dR =
      a > 1e-12 ? Eigen::AngleAxisd(a, dr / a).toRotationMatrix() : Eigen::Matrix3d::Identity();
  T.translation() += T.linear() * Eigen::Vector3d(d[0], d[1], d[2]);
  T.linear() = T.linear() * dR;
  T = orthonormalised(T);
}

using Costs = std::vector<std::unique_ptr<ceres::CostFunction>>;

// One robust solve from T over the inliers (the last round without the loss: outliers are out
// by then); false when fewer than 6 are left.
bool solve_round(Frame& f, const std::vector<int>& idx, const Costs& costs, bool robust,
                 const PoseOptimizerOptions& o, Eigen::Isometry3d& T) {
  double delta[6] = {0, 0, 0, 0, 0, 0};
  ceres::Problem::Options po;
  po.cost_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  ceres::HuberLoss huber2(std::sqrt(o.chi2_mono)), huber3(std::sqrt(o.chi2_rgbd));
  int used = 0;
  for (size_t j = 0; j < idx.size(); ++j) {
    if (f.outlier[idx[j]]) continue;
    const bool rgbd = costs[j]->num_residuals() == 3;
    problem.AddResidualBlock(costs[j].get(), robust ? (rgbd ? &huber3 : &huber2) : nullptr, delta);
    ++used;
  }
  if (used < 6) return false;
  solve_quietly(problem, ceres::DENSE_QR, o.iterations);
  apply_increment(T, delta);
  return true;
}

// Every match's cost re-made at T and classified by its χ² (an outlier may come back); the
// number of inliers.
int reclassify(Frame& f, const std::vector<int>& idx, const Eigen::Isometry3d& T,
               const std::vector<double>& scales, const PoseOptimizerOptions& o, Costs& costs) {
  int inliers = 0;
  const double zero[6] = {0, 0, 0, 0, 0, 0};
  const double* params[1] = {zero};
  for (size_t j = 0; j < idx.size(); ++j) {
    costs[j] = match_cost(f, idx[j], T, scales, o);
    double r[3];
    const bool valid = costs[j]->Evaluate(params, r, nullptr);
    const int n = costs[j]->num_residuals();
    double chi2 = 0;
    for (int m = 0; m < n; ++m) chi2 += r[m] * r[m];
    const bool out = !valid || chi2 > (n == 3 ? o.chi2_rgbd : o.chi2_mono);
    f.outlier[idx[j]] = out;
    inliers += !out;
  }
  return inliers;
}

// JᵀJ of the inliers at the optimum, over the right perturbation.
Matrix6d inlier_information(const Frame& f, const std::vector<int>& idx, const Costs& costs) {
  Matrix6d H = Matrix6d::Zero();
  const double zero[6] = {0, 0, 0, 0, 0, 0};
  const double* params[1] = {zero};
  for (size_t j = 0; j < idx.size(); ++j) {
    if (f.outlier[idx[j]]) continue;
    const int n = costs[j]->num_residuals();
    double r[3], J[18];
    double* jac[1] = {J};
    if (!costs[j]->Evaluate(params, r, jac)) continue;
    const Eigen::Map<Eigen::Matrix<double, Eigen::Dynamic, 6, Eigen::RowMajor>> Jm(J, n, 6);
    H += Jm.transpose() * Jm;
  }
  return H;
}

}  // namespace

PoseResult optimise_pose(Frame& f, const std::vector<double>& scales, const PoseOptimizerOptions& o) {
  PoseResult res;
  std::vector<int> idx;
  for (size_t i = 0; i < f.size(); ++i)
    if (f.matched[i]) idx.push_back(static_cast<int>(i)), f.outlier[i] = 0;
  if (idx.size() < 6) {
    for (int i : idx) f.outlier[i] = 1;
    return res;
  }
  Eigen::Isometry3d T = orthonormalised(f.T_wc);
  Costs costs(idx.size());
  int inliers = 0;
  for (int round = 0; round < o.rounds; ++round) {
    for (size_t j = 0; j < idx.size(); ++j) costs[j] = match_cost(f, idx[j], T, scales, o);
    if (!solve_round(f, idx, costs, round + 1 < o.rounds, o, T)) break;
    inliers = reclassify(f, idx, T, scales, o, costs);
  }
  f.T_wc = T;
  res.inliers = inliers;
  const Matrix6d H = inlier_information(f, idx, costs);
  Eigen::SelfAdjointEigenSolver<Matrix6d> es(H);
  res.min_eigenvalue = std::max(0.0, es.eigenvalues()(0));
  if (res.min_eigenvalue > 1e-9) res.covariance = H.inverse();
  res.ok = inliers >= 6;
  return res;
}

}  // namespace wisp::vision
