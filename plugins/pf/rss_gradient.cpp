#include "rss_gradient.hpp"

#include <cmath>

#include "rank_likelihood.hpp"
#include "wisp/residuals/rssi.hpp"

namespace wisp::pf {
namespace {

// RssiResidual's prediction, P(d0) 0 (it cancels in a difference): its residual of a 0 dBm
// reading with σ 1 is minus the predicted level.
double level_dbm(const Eigen::Vector2d& at, const Eigen::Vector2d& ap, double eta,
                 const RadioModel& m) {
  const RssiResidual<2> residual(0.0, 1.0, m.d0_m, m.min_distance_m, m.ap_height_m);
  const double path_loss[2] = {0.0, eta};
  double r = 0;
  residual(at.data(), ap.data(), path_loss, &r);
  return -r;
}

// log(Φ(a) − Φ(b)), a > b, without cancelling to log 0 in either tail.
double log_normal_interval(double a, double b) {
  if (a < 0) {
    const double la = log_normal_cdf(a);
    return la + std::log1p(-std::exp(log_normal_cdf(b) - la));
  }
  // Upper tail: Φ(a) − Φ(b) = Φ(−b) − Φ(−a).
  const double lb = log_normal_cdf(-b);
  return lb + std::log1p(-std::exp(log_normal_cdf(-a) - lb));
}

}  // namespace

RssTrend rss_trend(double before_dbm, double now_dbm, double sigma_db) {
  const double threshold = std::sqrt(2.0) * sigma_db;
  const double change = now_dbm - before_dbm;
  return change > threshold ? RssTrend::kRising
                            : change < -threshold ? RssTrend::kFalling : RssTrend::kFlat;
}

double log_trend_probability(RssTrend trend, const Eigen::Vector2d& at, double psi,
                             const Eigen::Vector2d& ap, double step_m, double sigma_db,
                             double eta, const RadioModel& model) {
  const Eigen::Vector2d from = at - step_m * Eigen::Vector2d(std::cos(psi), std::sin(psi));
  // The predicted change in units of the difference's σ; the test's threshold is one of them.
  const double m =
      (level_dbm(at, ap, eta, model) - level_dbm(from, ap, eta, model)) / (std::sqrt(2.0) * sigma_db);
  switch (trend) {
    case RssTrend::kRising: return log_normal_cdf(m - 1.0);
    case RssTrend::kFalling: return log_normal_cdf(-m - 1.0);
    case RssTrend::kFlat: return log_normal_interval(1.0 - m, -1.0 - m);
  }
  return 0.0;
}

void add_turn_evidence(TurnEvidence& e, const TrendCue& cue, const Eigen::Vector2d& at,
                       double theta, const Eigen::Vector2d& ap, double step_m, double eta,
                       const RadioModel& model) {
  auto log_p = [&](double psi) {
    return log_trend_probability(cue.trend, at, psi, ap, step_m, cue.sigma_db, eta, model);
  };
  e.ahead += log_p(theta);
  e.left += log_p(theta + M_PI / 2);
  e.right += log_p(theta - M_PI / 2);
  e.back += log_p(theta + M_PI);
}

}  // namespace wisp::pf
