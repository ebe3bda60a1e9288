#include "local_ba.hpp"

#include <ceres/autodiff_cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <set>

#include "wisp/residuals/reprojection.hpp"

namespace wisp::vision {
namespace {

struct PoseBlock {
  double t[3];
  double q[4];  // x y z w
};

LocalBaResult adjust(Map& map, std::set<int> free_kfs, const std::set<int>& points_in,
                     const std::vector<double>& scales, const LocalBaOptions& o) {
  LocalBaResult res;
  std::set<int> fixed_kfs;
  for (int p : points_in)
    for (const auto& ob : map.points[p].obs)
      if (!free_kfs.count(ob.first) && !map.keyframes[ob.first].bad) fixed_kfs.insert(ob.first);
  // Without a fixed keyframe the window floats (a 6-DoF gauge freedom the damping alone
  // resolves arbitrarily: degree-sized jumps of the newest keyframe). The oldest one anchors.
  if (fixed_kfs.empty() && free_kfs.size() > 1) {
    fixed_kfs.insert(*free_kfs.begin());
    free_kfs.erase(free_kfs.begin());
  }
  std::map<int, PoseBlock> poses;
  for (const std::set<int>* s : std::initializer_list<const std::set<int>*>{&free_kfs, &fixed_kfs})
    for (int k : *s) {
      const Eigen::Isometry3d& T = map.keyframes[k].frame.T_wc;
      const Eigen::Quaterniond q(T.linear());
      poses[k] = {{T.translation().x(), T.translation().y(), T.translation().z()},
                  {q.x(), q.y(), q.z(), q.w()}};
    }
  std::map<int, Eigen::Vector3d> pts;
  for (int p : points_in) pts[p] = map.points[p].pos;

  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  ceres::EigenQuaternionManifold manifold;
  ceres::HuberLoss huber2(std::sqrt(o.chi2_mono)), huber3(std::sqrt(o.chi2_rgbd));
  struct Obs {
    ceres::ResidualBlockId id;
    int point, kf, n;
  };
  std::vector<Obs> obs;
  for (auto& [pid, x] : pts) {
    for (const auto& [k, kp_i] : map.points[pid].obs) {
      auto it = poses.find(k);
      if (it == poses.end()) continue;
      const Frame& f = map.keyframes[k].frame;
      const cv::KeyPoint& kp = f.keypoints[kp_i];
      const PinholeModel K{f.k.fx, f.k.fy, f.k.cx, f.k.cy};
      const double sigma = scales[kp.octave];
      ceres::CostFunction* cost;
      int n;
      if (f.depth[kp_i] > 0) {
        cost = new ceres::AutoDiffCostFunction<RgbdReprojectionResidual, 3, 3, 4, 3>(
            new RgbdReprojectionResidual(K, kp.pt.x, kp.pt.y, f.depth[kp_i], o.bf, sigma));
        n = 3;
      } else {
        cost = new ceres::AutoDiffCostFunction<ReprojectionResidual, 2, 3, 4, 3>(
            new ReprojectionResidual(K, kp.pt.x, kp.pt.y, sigma));
        n = 2;
      }
      PoseBlock& b = it->second;
      const auto id = problem.AddResidualBlock(cost, n == 3 ? &huber3 : &huber2, b.t, b.q, x.data());
      obs.push_back({id, pid, k, n});
    }
  }
  for (auto& [k, b] : poses) {
    if (!problem.HasParameterBlock(b.q)) continue;
    problem.SetManifold(b.q, &manifold);
    if (fixed_kfs.count(k)) {
      problem.SetParameterBlockConstant(b.t);
      problem.SetParameterBlockConstant(b.q);
    }
  }
  res.keyframes = static_cast<int>(free_kfs.size());
  res.fixed = static_cast<int>(fixed_kfs.size());
  res.points = static_cast<int>(pts.size());
  res.observations = static_cast<int>(obs.size());
  if (obs.empty()) return res;

  ceres::Solver::Options so;
  so.linear_solver_type = ceres::SPARSE_SCHUR;
  so.max_num_iterations = o.iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  auto chi2_of = [&](const Obs& ob) {
    double r[3];
    double cost = 0;
    if (!problem.EvaluateResidualBlock(ob.id, false, &cost, r, nullptr)) return 1e30;
    double c = 0;
    for (int m = 0; m < ob.n; ++m) c += r[m] * r[m];
    return c;
  };
  ceres::Solve(so, &problem, &summary);
  // Second pass without the outliers of the first.
  std::vector<char> out(obs.size(), 0);
  for (size_t i = 0; i < obs.size(); ++i) {
    if (chi2_of(obs[i]) > (obs[i].n == 3 ? o.chi2_rgbd : o.chi2_mono)) {
      out[i] = 1;
      problem.RemoveResidualBlock(obs[i].id);
    }
  }
  ceres::Solve(so, &problem, &summary);

  for (int k : free_kfs) {
    const PoseBlock& b = poses[k];
    Eigen::Isometry3d& T = map.keyframes[k].frame.T_wc;
    T.linear() = Eigen::Quaterniond(b.q[3], b.q[0], b.q[1], b.q[2]).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(b.t[0], b.t[1], b.t[2]);
  }
  for (auto& [pid, x] : pts) map.points[pid].pos = x;
  for (size_t i = 0; i < obs.size(); ++i) {
    if (!out[i] && chi2_of(obs[i]) <= (obs[i].n == 3 ? o.chi2_rgbd : o.chi2_mono)) continue;
    map.erase_observation(obs[i].point, obs[i].kf);
    ++res.removed;
  }
  for (int p : points_in) map.update_point(p, scales);
  return res;
}

}  // namespace

LocalBaResult local_bundle_adjustment(Map& map, int kf, const std::vector<double>& scales,
                                      const LocalBaOptions& o) {
  std::set<int> kfs{kf};
  for (int k : map.best_covisible(kf, o.window - 1)) kfs.insert(k);
  std::set<int> points;
  for (int k : kfs)
    for (int p : map.keyframes[k].points)
      if (p >= 0 && !map.points[p].bad) points.insert(p);
  // The first keyframe anchors the gauge whenever it takes part.
  if (kfs.size() > 1) kfs.erase(0);
  return adjust(map, kfs, points, scales, o);
}

LocalBaResult full_bundle_adjustment(Map& map, int fixed_kf, const std::vector<double>& scales,
                                     const LocalBaOptions& o) {
  std::set<int> kfs, points;
  for (const KeyFrame& k : map.keyframes)
    if (!k.bad && k.id != fixed_kf) kfs.insert(k.id);
  for (size_t p = 0; p < map.points.size(); ++p)
    if (!map.points[p].bad) points.insert(static_cast<int>(p));
  return adjust(map, kfs, points, scales, o);
}

}  // namespace wisp::vision
