#pragma once
// How far to trust the fixes' covariances, estimated from the survey itself: two-fold
// cross-validation over the mapping walks (alternate walks in each fold). Each fold's scans
// are located against the AP map and the fingerprints of the other fold's, and the squared
// Mahalanobis distance of each fix's error under its own covariance is collected. A right
// covariance gives a median of 1.386 (χ² with 2 degrees of freedom); the ratio of the median
// found to that is the factor the covariance is inflated by (never below 1).
#include <Eigen/Core>
#include <vector>

#include <optional>
#include <utility>

#include "ap_mapper.hpp"
#include "gp_options.hpp"
#include "radio_map.hpp"
#include "scan_filter.hpp"
#include "tracker.hpp"

namespace wisp::wifi {

struct CalibrationScan {
  double t = 0;
  Eigen::Vector2d pose = Eigen::Vector2d::Zero();
  std::vector<UsableReading> strong;       ///< readings at or above β (mapping, tracking)
  std::vector<UsableReading> fingerprint;  ///< readings at or above the fingerprint threshold
  /// The readings mapped from this scan and where each was taken (mapping.at_last_seen);
  /// empty: `strong` at `pose`.
  std::vector<std::pair<UsableReading, Eigen::Vector2d>> mapped;
};

struct FixInflation {
  double model = 1.0, wknn = 1.0;  ///< variance factors
  size_t model_fixes = 0, wknn_fixes = 0;  ///< held-out fixes behind each
};

struct FixCalibrationOptions {
  double walk_gap_s = 8.0;   ///< a gap this long between survey scans starts a new walk
  double wknn_floor_m = 1.0; ///< the WKNN fix's covariance floor, as the sensor adds it
  double min_eigenvalue = 0; ///< as tracking.min_eigenvalue
};

FixInflation calibrate_fix_covariances(const std::vector<CalibrationScan>& scans,
                                       const FixCalibrationOptions& options,
                                       const ApMapperOptions& mapper, const TrackerOptions& tracker,
                                       const RadioMapOptions& radio);

/// The GP fix's temperature, by cross-validation over gp.calibration_folds folds of the
/// mapping walks (walk k in fold k mod K): each fold's scans are located on the GP map of the
/// other folds' readings (a map of (K−1)/K of the survey, so its errors are close to the full
/// map's), and τ is the smallest candidate at which 95 % of
/// the errors lie inside their 95 % ellipses (squared Mahalanobis distance under the
/// posterior covariance at most χ²(2)'s 95 % quantile). If even the largest is too
/// confident, the covariance is also inflated (`inflation`) by what remains.
///
/// With more than one candidate threshold (gp.calibration_thresholds_dbm), the same folds
/// first choose β: the candidate whose held-out fixes have the smallest RMSE. Weak readings
/// help where the map has heard them often (a dense survey) and hurt where it has not.
struct GpCalibration {
  double temperature = 1.0, inflation = 1.0;
  double threshold_dbm = -1e9;  ///< β chosen (the lowest reading mapped and tracked)
  size_t fixes = 0;
  std::vector<std::pair<double, double>> threshold_rmse_m;  ///< each candidate's held-out RMSE
};

GpCalibration calibrate_gp(const std::vector<CalibrationScan>& scans,
                           const FixCalibrationOptions& options, const ApMapperOptions& mapper,
                           const GpOptions& gp, int min_aps, std::vector<double> thresholds_dbm,
                           const std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& floor_box);

/// An AP mapper fed with the mapped readings (at or above `threshold_dbm`) of `scans`.
ApMapper map_scans(const std::vector<CalibrationScan>& scans, const ApMapperOptions& options,
                   double threshold_dbm, const std::vector<int>* walk = nullptr, int skip_fold = -1,
                   int folds = 2);

}  // namespace wisp::wifi
