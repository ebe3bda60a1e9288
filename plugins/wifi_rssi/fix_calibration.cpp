#include "fix_calibration.hpp"

#include "error_stats.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace wisp::wifi {
namespace {

constexpr double kChi2MedianDof2 = 1.3862943611198906;  // 2 ln 2

}  // namespace

// The fold unit: a walk (a new one after each gap). A survey that is one long walk (a robot's
// laps) is cut into eight stretches of equal duration instead, so the folds alternate.
static std::vector<int> walks_of(const std::vector<CalibrationScan>& scans, double gap_s) {
  std::vector<int> walk(scans.size(), 0);
  for (size_t i = 1; i < scans.size(); ++i)
    walk[i] = walk[i - 1] + (scans[i].t - scans[i - 1].t > gap_s ? 1 : 0);
  if (scans.size() >= 2 && walk.back() == 0) {
    const double t0 = scans.front().t, span = scans.back().t - t0;
    if (span > 0)
      for (size_t i = 0; i < scans.size(); ++i)
        walk[i] = std::min(7, static_cast<int>(8.0 * (scans[i].t - t0) / span));
  }
  return walk;
}

ApMapper map_scans(const std::vector<CalibrationScan>& scans, const ApMapperOptions& options,
                   double threshold_dbm, const std::vector<int>* walk, int skip_fold,
                   int folds) {
  ApMapper mapper(options);
  for (size_t i = 0; i < scans.size(); ++i) {
    if (walk && (*walk)[i] % folds == skip_fold) continue;
    if (scans[i].mapped.empty()) {
      for (const auto& r : scans[i].strong)
        if (r.rssi_dbm >= threshold_dbm) mapper.add(r.ap, scans[i].pose, r.rssi_dbm);
    } else {
      for (const auto& [r, at] : scans[i].mapped)
        if (r.rssi_dbm >= threshold_dbm) mapper.add(r.ap, at, r.rssi_dbm);
    }
  }
  mapper.update(/*force=*/true);
  return mapper;
}

GpCalibration calibrate_gp(const std::vector<CalibrationScan>& scans,
                           const FixCalibrationOptions& o, const ApMapperOptions& mapper_options,
                           const GpOptions& gp, int min_aps, std::vector<double> thresholds,
                           const std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& floor_box) {
  const std::vector<int> walk = walks_of(scans, o.walk_gap_s);
  struct Held {
    ScanLikelihood likelihood;
    Eigen::Vector2d truth;
  };
  GpLocatorOptions locator = gp.locator;
  locator.min_aps = min_aps;
  // The held-out likelihoods of every scan at threshold β.
  const auto held_out = [&](double beta) {
    std::vector<Held> held;
    for (int fold = 0; fold < gp.calibration_folds; ++fold) {
      const ApMapper mapper = map_scans(scans, mapper_options, beta, &walk, fold, gp.calibration_folds);
      if (mapper.aps().empty()) continue;
      const GpRadioMap map(mapper, mapper_options.model, gp.map);
      const GpLocator loc(map, mapper, locator, floor_box);
      for (size_t i = 0; i < scans.size(); ++i) {
        if (walk[i] % gp.calibration_folds != fold) continue;
        ScanLikelihood l = loc.likelihood(above(scans[i].strong, beta));
        if (!l.cells.empty()) held.push_back({std::move(l), scans[i].pose});
      }
    }
    return held;
  };
  GpCalibration c;
  std::sort(thresholds.begin(), thresholds.end());
  std::vector<Held> held;
  double best_rmse = std::numeric_limits<double>::infinity();
  for (double beta : thresholds) {
    std::vector<Held> h = held_out(beta);
    double ss = 0;
    size_t n = 0;
    for (const Held& x : h) {
      const GpFix f = posterior_fix(x.likelihood, 1.0, locator);
      if (!f.ok) continue;
      ss += (f.position - x.truth).squaredNorm();
      ++n;
    }
    const double rmse = n ? std::sqrt(ss / static_cast<double>(n)) : std::numeric_limits<double>::infinity();
    c.threshold_rmse_m.emplace_back(beta, rmse);
    if (thresholds.size() == 1 || rmse < best_rmse) {
      best_rmse = rmse;
      c.threshold_dbm = beta;
      held = std::move(h);
    }
  }
  c.fixes = held.size();
  if (held.empty() || gp.temperatures.empty()) return c;
  // The GP's errors have heavy tails (a scan that fits two places): τ is chosen so that 95 %
  // of the held-out errors lie inside their 95 % ellipses, not so that the median fits.
  constexpr double kChi2Dof2Q95 = 5.991464547107979;
  double chosen_q95 = 0;
  for (double tau : gp.temperatures) {
    std::vector<double> d2;
    d2.reserve(held.size());
    for (const Held& h : held) {
      const GpFix f = posterior_fix(h.likelihood, tau, locator);
      if (!f.ok || !(f.covariance.determinant() > 0)) continue;
      const Eigen::Vector2d e = f.position - h.truth;
      d2.push_back(e.dot(f.covariance.inverse() * e));
    }
    if (d2.empty()) continue;
    c.temperature = tau;
    const size_t k = std::min(d2.size() - 1, static_cast<size_t>(std::ceil(0.95 * d2.size())) - 1);
    std::nth_element(d2.begin(), d2.begin() + static_cast<std::ptrdiff_t>(k), d2.end());
    chosen_q95 = d2[k];
    if (chosen_q95 <= kChi2Dof2Q95) break;
  }
  c.inflation = std::max(1.0, chosen_q95 / kChi2Dof2Q95);
  return c;
}

FixInflation calibrate_fix_covariances(const std::vector<CalibrationScan>& scans,
                                       const FixCalibrationOptions& o,
                                       const ApMapperOptions& mapper_options,
                                       const TrackerOptions& tracker_options,
                                       const RadioMapOptions& radio_options) {
  const std::vector<int> walk = walks_of(scans, o.walk_gap_s);
  std::vector<double> model_d2, wknn_d2;
  for (int fold = 0; fold < 2; ++fold) {
    // The other fold maps.
    const ApMapper mapper = map_scans(scans, mapper_options,
                                      -std::numeric_limits<double>::infinity(), &walk, fold);
    RadioMap radio(radio_options);
    for (size_t i = 0; i < scans.size(); ++i)
      if (walk[i] % 2 != fold && !scans[i].fingerprint.empty())
        radio.add(Fingerprint{scans[i].t, scans[i].pose, scans[i].fingerprint});
    Tracker tracker(tracker_options);
    for (size_t i = 0; i < scans.size(); ++i) {
      if (walk[i] % 2 != fold) continue;
      tracker.reset();
      const TrackResult r = tracker.locate(scans[i].strong, mapper.aps(), scans[i].t);
      if (r.ok && r.min_eigenvalue >= o.min_eigenvalue) {
        const Eigen::Vector2d e = r.position - scans[i].pose;
        model_d2.push_back(e.dot(r.information * e));
      }
      if (radio.entries().empty() || scans[i].fingerprint.empty()) continue;
      const auto nb = radio.neighbours(scans[i].fingerprint);
      if (nb.empty()) continue;
      const Eigen::Vector2d w = radio.weighted_mean(nb);
      const Eigen::Matrix2d cov = radio.weighted_covariance(nb, w) +
                                  o.wknn_floor_m * o.wknn_floor_m * Eigen::Matrix2d::Identity();
      if (!(cov.determinant() > 0)) continue;
      const Eigen::Vector2d e = w - scans[i].pose;
      wknn_d2.push_back(e.dot(cov.inverse() * e));
    }
  }
  FixInflation f;
  f.model_fixes = model_d2.size();
  f.wknn_fixes = wknn_d2.size();
  if (!model_d2.empty()) f.model = std::max(1.0, upper_median(model_d2) / kChi2MedianDof2);
  if (!wknn_d2.empty()) f.wknn = std::max(1.0, upper_median(wknn_d2) / kChi2MedianDof2);
  return f;
}

}  // namespace wisp::wifi
