#include "local_ba.hpp"

#include <ceres/autodiff_cost_function.h>
#include <ceres/loss_function.h>
#include <ceres/manifold.h>
#include <ceres/problem.h>
#include <ceres/solver.h>

#include <set>

#include "wisp/residuals/quiet_solve.hpp"
#include "wisp/residuals/reprojection.hpp"

namespace wisp::vision {
namespace {

LocalBaJob prepare(const Map& map, std::set<int> free_kfs, const std::set<int>& points_in,
                   const std::vector<double>& scales, const LocalBaOptions& o) {
  LocalBaJob job;
  job.options = o;
  job.points_in = points_in;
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
  for (const std::set<int>* s : std::initializer_list<const std::set<int>*>{&free_kfs, &fixed_kfs})
    for (int k : *s) {
      const Eigen::Isometry3d& T = map.keyframes[k].frame.T_wc;
      const Eigen::Quaterniond q(T.linear());
      job.poses[k] = {{T.translation().x(), T.translation().y(), T.translation().z()},
                      {q.x(), q.y(), q.z(), q.w()}};
    }
  for (int p : points_in) job.points[p] = map.points[p].pos;
  for (const auto& [pid, x] : job.points) {
    for (const auto& [k, kp_i] : map.points[pid].obs) {
      if (!job.poses.count(k)) continue;
      const Frame& f = map.keyframes[k].frame;
      const cv::KeyPoint& kp = f.keypoints[kp_i];
      job.observations.push_back({pid, k, PinholeModel{f.k.fx, f.k.fy, f.k.cx, f.k.cy}, kp.pt.x,
                                  kp.pt.y, f.depth[kp_i] > 0 ? f.depth[kp_i] : 0.0,
                                  scales[kp.octave]});
    }
  }
  job.free_kfs = std::move(free_kfs);
  job.fixed_kfs = std::move(fixed_kfs);
  return job;
}

}  // namespace

void solve(LocalBaJob& job) {
  const LocalBaOptions& o = job.options;
  LocalBaResult& res = job.result;
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  po.manifold_ownership = ceres::DO_NOT_TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  ceres::EigenQuaternionManifold manifold;
  ceres::HuberLoss huber2(std::sqrt(o.chi2_mono)), huber3(std::sqrt(o.chi2_rgbd));
  struct Obs {
    ceres::ResidualBlockId id;
    int n;
  };
  std::vector<Obs> obs;
  for (const LocalBaJob::Observation& ob : job.observations) {
    ceres::CostFunction* cost;
    int n;
    if (ob.depth > 0) {
      cost = new ceres::AutoDiffCostFunction<RgbdReprojectionResidual, 3, 3, 4, 3>(
          new RgbdReprojectionResidual(ob.k, ob.u, ob.v, ob.depth, o.bf, ob.sigma));
      n = 3;
    } else {
      cost = new ceres::AutoDiffCostFunction<ReprojectionResidual, 2, 3, 4, 3>(
          new ReprojectionResidual(ob.k, ob.u, ob.v, ob.sigma));
      n = 2;
    }
    LocalBaJob::PoseBlock& b = job.poses.at(ob.kf);
    const auto id = problem.AddResidualBlock(cost, n == 3 ? &huber3 : &huber2, b.t, b.q,
                                             job.points.at(ob.point).data());
    obs.push_back({id, n});
  }
  for (auto& [k, b] : job.poses) {
    if (!problem.HasParameterBlock(b.q)) continue;
    problem.SetManifold(b.q, &manifold);
    if (job.fixed_kfs.count(k)) {
      problem.SetParameterBlockConstant(b.t);
      problem.SetParameterBlockConstant(b.q);
    }
  }
  res.keyframes = static_cast<int>(job.free_kfs.size());
  res.fixed = static_cast<int>(job.fixed_kfs.size());
  res.points = static_cast<int>(job.points.size());
  res.observations = static_cast<int>(obs.size());
  job.remove.assign(obs.size(), 0);
  if (obs.empty()) return;

  const ceres::Solver::Options so = quiet_solver_options(ceres::SPARSE_SCHUR, o.iterations);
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
  for (size_t i = 0; i < obs.size(); ++i)
    job.remove[i] = out[i] || chi2_of(obs[i]) > (obs[i].n == 3 ? o.chi2_rgbd : o.chi2_mono);
}

LocalBaResult apply(Map& map, const LocalBaJob& job, const std::vector<double>& scales) {
  LocalBaResult res = job.result;
  if (job.observations.empty()) return res;  // nothing was solved
  for (int k : job.free_kfs) {
    const LocalBaJob::PoseBlock& b = job.poses.at(k);
    Eigen::Isometry3d& T = map.keyframes[k].frame.T_wc;
    T.linear() = Eigen::Quaterniond(b.q[3], b.q[0], b.q[1], b.q[2]).normalized().toRotationMatrix();
    T.translation() = Eigen::Vector3d(b.t[0], b.t[1], b.t[2]);
  }
  for (const auto& [pid, x] : job.points) map.points[pid].pos = x;
  for (size_t i = 0; i < job.observations.size(); ++i) {
    if (!job.remove[i]) continue;
    map.erase_observation(job.observations[i].point, job.observations[i].kf);
    ++res.removed;
  }
  for (int p : job.points_in) map.update_point(p, scales);
  return res;
}

LocalBaJob prepare_local_ba(const Map& map, int kf, const std::vector<double>& scales,
                            const LocalBaOptions& o) {
  std::set<int> kfs{kf};
  for (int k : map.best_covisible(kf, o.window - 1)) kfs.insert(k);
  std::set<int> points;
  for (int k : kfs)
    for (int p : map.keyframes[k].points)
      if (p >= 0 && !map.points[p].bad) points.insert(p);
  // The first keyframe anchors the gauge whenever it takes part.
  if (kfs.size() > 1) kfs.erase(0);
  LocalBaJob job = prepare(map, kfs, points, scales, o);
  job.kf = kf;
  return job;
}

LocalBaResult local_bundle_adjustment(Map& map, int kf, const std::vector<double>& scales,
                                      const LocalBaOptions& o) {
  LocalBaJob job = prepare_local_ba(map, kf, scales, o);
  solve(job);
  return apply(map, job, scales);
}

LocalBaResult full_bundle_adjustment(Map& map, int fixed_kf, const std::vector<double>& scales,
                                     const LocalBaOptions& o) {
  std::set<int> kfs, points;
  for (const KeyFrame& k : map.keyframes)
    if (!k.bad && k.id != fixed_kf) kfs.insert(k.id);
  for (size_t p = 0; p < map.points.size(); ++p)
    if (!map.points[p].bad) points.insert(static_cast<int>(p));
  LocalBaJob job = prepare(map, kfs, points, scales, o);
  solve(job);
  return apply(map, job, scales);
}

}  // namespace wisp::vision
