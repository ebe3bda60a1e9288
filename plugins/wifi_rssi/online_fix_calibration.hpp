#pragma once
// How far to trust the fixes when the AP map is built online (pose_source estimator), where
// there is no survey to cross-validate on: each fix is compared with the estimator's own pose
// at its time, which another sensor (vision, odometry) holds far tighter than a WiFi fix.
//
// Two factors come out of those innovations:
// - the inflation, the median squared Mahalanobis distance of the innovations under the
//   fixes' own covariance over its value for a right covariance (χ²(2)'s median, 2 ln 2);
// - the correlation factor, 1 + 2 Σ ρ(k) over the lags k of the whitened innovations'
//   autocorrelation up to its first non-positive value (the integrated autocorrelation time):
//   consecutive fixes share the errors of one online map, so n of them in a row carry the
//   information of n over this many independent ones.
// A fix's information is JᵀJ over their product. Neither is trusted before min_fixes.
#include <cstddef>
#include <vector>

#include <Eigen/Core>

namespace wisp::wifi {

struct OnlineFixCalibrationOptions {
  size_t min_fixes = 20;   ///< innovations before the factors are estimated (before: none)
  /// Longest lag of the autocorrelation sum; 0: a quarter of the innovations (the longest
  /// lag the series can estimate at all).
  size_t max_lag = 0;
};

class OnlineFixCalibration {
 public:
  explicit OnlineFixCalibration(OnlineFixCalibrationOptions options = {}) : options_(options) {}

  /// One fix (its position and information JᵀJ) and the estimator's position at its time.
  void add(const Eigen::Vector2d& fix, const Eigen::Matrix2d& information,
           const Eigen::Vector2d& reference);

  bool ready() const { return whitened_.size() >= options_.min_fixes; }
  size_t samples() const { return whitened_.size(); }
  /// Median d² over 2 ln 2, at least 1; 1 before ready().
  double inflation() const;
  /// 1 + 2 Σ ρ(k), at least 1; 1 before ready().
  double correlation_factor() const;

 private:
  OnlineFixCalibrationOptions options_;
  std::vector<Eigen::Vector2d> whitened_;  ///< Lᵀe, LLᵀ = information, in arrival order
};

}  // namespace wisp::wifi
