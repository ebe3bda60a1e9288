#include "ap_mapper.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "wisp/residuals/priors.hpp"
#include "wisp/residuals/quiet_solve.hpp"

namespace wisp::wifi {

void ApMapper::append(const std::string& ap, const Reading& r, bool fresh) {
  Track& t = tracks_[ap];
  t.readings.push_back(r);
  t.dirty = t.dirty || fresh;
  ++readings_;
}

void ApMapper::add(const std::string& ap, const Eigen::Vector2d& pose, double rssi_dbm,
                   bool fresh) {
  append(ap, {pose.x(), pose.y(), rssi_dbm}, fresh);
}

void ApMapper::add_at(double t, const std::string& ap, const Eigen::Vector2d& pose,
                      double rssi_dbm) {
  append(ap, {pose.x(), pose.y(), rssi_dbm, t}, true);
}

size_t ApMapper::reanchor(const std::function<std::optional<Eigen::Vector2d>(double)>& pose_at) {
  size_t moved = 0;
  for (auto& [id, track] : tracks_) {
    Eigen::Vector2d shift = Eigen::Vector2d::Zero();
    size_t n = 0;
    for (auto& r : track.readings) {
      if (!std::isfinite(r.t)) continue;
      const std::optional<Eigen::Vector2d> p = pose_at(r.t);
      // Exact comparison: any revision counts; a pose that did not move costs no solve.
      if (!p || (p->x() == r.x && p->y() == r.y)) continue;
      shift += *p - Eigen::Vector2d(r.x, r.y);
      ++n;
      r.x = p->x();
      r.y = p->y();
    }
    if (!n) continue;
    track.dirty = true;
    moved += n;
    // The re-solve starts from the AP moved with its readings: a stretch moved as a whole
    // moves its AP as much, and a start left behind could settle on the mirror image of a
    // walk that passed the AP on one side.
    if (const auto it = aps_.find(id); it != aps_.end())
      it->second.position += shift / static_cast<double>(track.readings.size());
  }
  return moved;
}

const std::vector<ApMapper::Reading>& ApMapper::readings_of(const std::string& ap) const {
  static const std::vector<Reading> kNone;
  const auto it = tracks_.find(ap);
  return it == tracks_.end() ? kNone : it->second.readings;
}

void ApMapper::mark_unsolved() {
  for (auto& [id, track] : tracks_)
    if (!aps_.count(id)) track.dirty = true;
}

void ApMapper::set_model(const RssiModelOptions& model) {
  options_.model = model;
  for (auto& [id, track] : tracks_) track.dirty = !track.readings.empty();
}

void ApMapper::restore(const ApEstimate& ap) {
  aps_[ap.id] = ap;
  tracks_[ap.id].solved_with = static_cast<size_t>(std::max(0, ap.observations));
}

size_t ApMapper::update(bool force) {
  size_t solved = 0;
  for (auto& [id, track] : tracks_) {
    const size_t n = track.readings.size();
    if (!track.dirty || static_cast<int>(n) < options_.min_observations) continue;
    if (!force && aps_.count(id) &&
        static_cast<double>(n) < (1.0 + options_.resolve_growth) * track.solved_with)
      continue;
    solve(id, track);
    track.dirty = false;
    track.solved_with = n;
    ++solved;
  }
  return solved;
}

namespace {

using Readings = std::vector<ApMapper::Reading>;

// The mean of the poses an AP was heard from (weighted by received power when asked): the
// initial position and the anchor of its position prior.
Eigen::Vector2d heard_from_mean(const Readings& readings, bool rssi_weighted) {
  Eigen::Vector2d mean = Eigen::Vector2d::Zero();
  double wsum = 0;
  for (const auto& r : readings) {
    const double w = rssi_weighted ? std::pow(10.0, r.rssi_dbm / 10.0) : 1.0;
    mean += w * Eigen::Vector2d(r.x, r.y);
    wsum += w;
  }
  return mean / wsum;
}

// The fit's position covariance (from the Gauss-Newton Hessian of the 4 unknowns with their
// priors) and its residual spread, at e's position, P(d0) and η.
void put_covariance(const Readings& readings, const ApMapperOptions& options, ApEstimate& e) {
  const double ap[2] = {e.position.x(), e.position.y()};
  const double pl[2] = {e.p0_dbm, e.eta};
  Eigen::Matrix4d H = Eigen::Matrix4d::Zero();
  double ss = 0;
  const RssiModelOptions& mo = options.model;
  const double k = 10.0 / std::log(10.0);
  for (const auto& r : readings) {
    const double dx = ap[0] - r.x, dy = ap[1] - r.y;
    const double d2 = dx * dx + dy * dy + mo.height_m * mo.height_m +
                      mo.min_distance_m * mo.min_distance_m;
    const double pred = path_loss_dbm(pl[0], pl[1], std::sqrt(d2), mo.d0_m) -
                        mo.wall_loss_db({ap[0], ap[1]}, {r.x, r.y});
    ss += (r.rssi_dbm - pred) * (r.rssi_dbm - pred);
    // d(pred)/d[ax, ay, p0, eta], whitened.
    Eigen::Vector4d j(-pl[1] * k * dx / d2, -pl[1] * k * dy / d2, 1.0,
                      -10.0 * std::log10(std::sqrt(d2) / mo.d0_m));
    j /= mo.sigma_db;
    H += j * j.transpose();
  }
  H(0, 0) += 1.0 / (options.position_prior_sigma_m * options.position_prior_sigma_m);
  H(1, 1) += 1.0 / (options.position_prior_sigma_m * options.position_prior_sigma_m);
  H(2, 2) += 1.0 / (options.p0_prior_sigma_db * options.p0_prior_sigma_db);
  H(3, 3) += 1.0 / (options.eta_prior_sigma * options.eta_prior_sigma);
  const Eigen::Matrix4d C = H.ldlt().solve(Eigen::Matrix4d::Identity());
  e.covariance = C.allFinite() ? Eigen::Matrix2d(C.topLeftCorner<2, 2>())
                               : Eigen::Matrix2d::Identity() * 1e6;
  e.sigma_db = std::sqrt(ss / static_cast<double>(readings.size()));
}

}  // namespace

void ApMapper::solve(const std::string& id, const Track& track) {
  const Eigen::Vector2d mean = heard_from_mean(track.readings, options_.rssi_weighted_init);

  auto found = aps_.find(id);
  const bool warm = found != aps_.end();
  double ap[2] = {mean.x(), mean.y()};
  double pl[2] = {options_.p0_prior_dbm, options_.eta_prior};
  if (warm) {
    ap[0] = found->second.position.x();
    ap[1] = found->second.position.y();
    pl[0] = found->second.p0_dbm;
    pl[1] = found->second.eta;
  }

  ceres::Problem::Options po;
  po.loss_function_ownership = ceres::TAKE_OWNERSHIP;
  ceres::Problem problem(po);
  ceres::LossFunction* loss = make_loss(options_.model);  // shared; the problem deletes it once
  for (const auto& r : track.readings)
    problem.AddResidualBlock(
        new ceres::AutoDiffCostFunction<ApSideResidual, 1, 2, 2>(
            new ApSideResidual(options_.model, r.rssi_dbm, r.x, r.y)),
        loss, ap, pl);
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<PathLossPriorResidual, 2, 2>(new PathLossPriorResidual(
          options_.p0_prior_dbm, options_.p0_prior_sigma_db, options_.eta_prior,
          options_.eta_prior_sigma)),
      nullptr, pl);
  const double m[2] = {mean.x(), mean.y()};
  problem.AddResidualBlock(
      new ceres::AutoDiffCostFunction<PointPriorResidual<2>, 2, 2>(
          new PointPriorResidual<2>(m, options_.position_prior_sigma_m)),
      nullptr, ap);
  // η outside [0.5, 6] is not a path-loss exponent but a model that explains noise.
  problem.SetParameterLowerBound(pl, 1, 0.5);
  problem.SetParameterUpperBound(pl, 1, 6.0);

  solve_quietly(problem, ceres::DENSE_QR, options_.max_iterations);

  ApEstimate e;
  e.id = id;
  e.observations = static_cast<int>(track.readings.size());
  if (!std::isfinite(ap[0]) || !std::isfinite(ap[1]) || !std::isfinite(pl[0]) ||
      !std::isfinite(pl[1])) {
    ap[0] = mean.x();
    ap[1] = mean.y();
    pl[0] = options_.p0_prior_dbm;
    pl[1] = options_.eta_prior;
  }
  e.position = {ap[0], ap[1]};
  e.p0_dbm = pl[0];
  e.eta = pl[1];

  put_covariance(track.readings, options_, e);
  aps_[id] = e;
}

}  // namespace wisp::wifi
