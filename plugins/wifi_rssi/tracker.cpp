#include "tracker.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>

#include <Eigen/Eigenvalues>

#include "wisp/residuals/quiet_solve.hpp"

namespace wisp::wifi {
namespace {

struct Observed {
  const ApEstimate* ap;
  double rssi_dbm;
};

double solve_from(const TrackerOptions& o, const std::vector<Observed>& obs, double* xy) {
  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  po.enable_fast_removal = false;
  ceres::Problem problem(po);
  ceres::LossFunction* loss = make_loss(o.model);
  for (const auto& ob : obs) {
    const double a[2] = {ob.ap->position.x(), ob.ap->position.y()};
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PoseSideResidual, 1, 2>(
                                 new PoseSideResidual(o.model, ob.rssi_dbm, a, ob.ap->p0_dbm,
                                                      ob.ap->eta)),
                             loss, xy);
  }
  return solve_quietly(problem, ceres::DENSE_QR, o.max_iterations);
}

// With walls the cost has a step at each wall, and a local solve does not leave the room it
// starts in: the best few points of a grid over the APs heard (within the building) are
// starts too.
void add_grid_starts(const TrackerOptions& o, const std::vector<Observed>& obs,
                     std::vector<Eigen::Vector2d>& starts) {
  constexpr int kCells = 400, kKept = 3;
  Eigen::Vector2d lo = obs.front().ap->position, hi = lo;
  for (const Observed& ob : obs) {
    lo = lo.cwiseMin(ob.ap->position);
    hi = hi.cwiseMax(ob.ap->position);
  }
  if (!o.model.floor_plan->empty()) {  // the receiver is in the building, near the APs
    lo = lo.cwiseMax(o.model.floor_plan->lo());
    hi = hi.cwiseMin(o.model.floor_plan->hi());
    if ((hi.array() < lo.array()).any()) return;
  }
  // Ceres' cost, ½ Σ ρ(r²), at each cell, without a solve.
  std::vector<PoseSideResidual> residuals;
  residuals.reserve(obs.size());
  for (const Observed& ob : obs)
    residuals.emplace_back(o.model, ob.rssi_dbm, ob.ap->position.data(), ob.ap->p0_dbm, ob.ap->eta);
  const std::unique_ptr<ceres::LossFunction> loss(make_loss(o.model));
  const auto cost_at = [&](const double* xy) {
    double cost = 0;
    for (const PoseSideResidual& r : residuals) {
      double e = 0;
      r(xy, &e);
      double rho[3] = {e * e, 1, 0};
      if (loss) loss->Evaluate(e * e, rho);
      cost += 0.5 * rho[0];
    }
    return cost;
  };
  const Eigen::Vector2d size = hi - lo;
  const double step = std::max(0.5, std::sqrt(std::max(size.prod(), 1.0) / kCells));
  std::vector<std::pair<double, Eigen::Vector2d>> scored;
  for (double x = lo.x() + step / 2; x < hi.x() + step / 2; x += step)
    for (double y = lo.y() + step / 2; y < hi.y() + step / 2; y += step) {
      const double xy[2] = {x, y};
      scored.emplace_back(cost_at(xy), Eigen::Vector2d(x, y));
    }
  const size_t kept = std::min<size_t>(kKept, scored.size());
  std::partial_sort(scored.begin(), scored.begin() + kept, scored.end(),
                    [](const auto& a, const auto& b) { return a.first < b.first; });
  for (size_t i = 0; i < kept; ++i) starts.push_back(scored[i].second);
}

}  // namespace

TrackResult Tracker::locate(const std::vector<UsableReading>& scan,
                            const std::map<std::string, ApEstimate>& aps, double t,
                            const std::optional<Eigen::Vector2d>& extra_guess) {
  TrackResult res;
  std::vector<Observed> obs;
  for (const auto& r : scan) {
    auto it = aps.find(r.ap);
    if (it != aps.end()) obs.push_back({&it->second, r.rssi_dbm});
  }
  res.aps_used = static_cast<int>(obs.size());
  if (res.aps_used < options_.min_aps) return res;

  // Starting points: the strongest APs' power-weighted centroid (scan is strongest first),
  // the previous fix if recent, a caller's guess.
  std::vector<Eigen::Vector2d> starts;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  double wsum = 0;
  for (size_t i = 0; i < obs.size() && static_cast<int>(i) < options_.init_strongest; ++i) {
    const double w = std::pow(10.0, (obs[i].rssi_dbm - obs[0].rssi_dbm) / 10.0);
    c += w * obs[i].ap->position;
    wsum += w;
  }
  starts.push_back(c / wsum);
  if (previous_ && t - previous_->first <= options_.previous_max_age_s &&
      t >= previous_->first)
    starts.push_back(previous_->second);
  if (extra_guess && extra_guess->allFinite()) starts.push_back(*extra_guess);
  if (options_.model.floor_plan) add_grid_starts(options_, obs, starts);

  double best_cost = std::numeric_limits<double>::infinity();
  for (const auto& s : starts) {
    double xy[2] = {s.x(), s.y()};
    const double cost = solve_from(options_, obs, xy);
    if (std::isfinite(cost) && std::isfinite(xy[0]) && std::isfinite(xy[1]) &&
        cost < best_cost) {
      best_cost = cost;
      res.position = {xy[0], xy[1]};
    }
  }
  if (!std::isfinite(best_cost)) return res;

  // JᵀJ of the whitened residuals at the solution, analytically.
  const RssiModelOptions& mo = options_.model;
  const double k = 10.0 / std::log(10.0);
  Eigen::Matrix2d H = Eigen::Matrix2d::Zero();
  double ss = 0;
  for (const auto& ob : obs) {
    const Eigen::Vector2d d = res.position - ob.ap->position;
    const double d2 = d.squaredNorm() + mo.height_m * mo.height_m +
                      mo.min_distance_m * mo.min_distance_m;
    const double pred = path_loss_dbm(ob.ap->p0_dbm, ob.ap->eta, std::sqrt(d2), mo.d0_m) -
                        mo.wall_loss_db(ob.ap->position, res.position);
    ss += (ob.rssi_dbm - pred) * (ob.rssi_dbm - pred);
    const Eigen::Vector2d j = (ob.ap->eta * k / (d2 * mo.sigma_db)) * d;
    H += j * j.transpose();
  }
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> eig(H);
  res.min_eigenvalue = std::max(0.0, eig.eigenvalues()(0));
  res.information = H;
  res.covariance = res.min_eigenvalue > 1e-12
                       ? Eigen::Matrix2d(H.inverse())
                       : Eigen::Matrix2d(Eigen::Matrix2d::Identity() * 1e12);
  res.rms_db = std::sqrt(ss / static_cast<double>(obs.size()));
  res.ok = res.position.allFinite() && H.allFinite();
  if (res.ok) previous_ = std::make_pair(t, res.position);
  return res;
}

}  // namespace wisp::wifi
