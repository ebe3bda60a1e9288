#pragma once
// How far to trust the fixes' covariances, estimated from the survey itself: two-fold
// cross-validation over the mapping walks (alternate walks in each fold). Each fold's scans
// are located against the AP map and the fingerprints of the other fold's, and the squared
// Mahalanobis distance of each fix's error under its own covariance is collected. A right
// covariance gives a median of 1.386 (χ² with 2 degrees of freedom); the ratio of the median
// found to that is the factor the covariance is inflated by (never below 1).
#include <Eigen/Core>
#include <vector>

#include "ap_mapper.hpp"
#include "radio_map.hpp"
#include "scan_filter.hpp"
#include "tracker.hpp"

namespace wisp::wifi {

struct CalibrationScan {
  double t = 0;
  Eigen::Vector2d pose = Eigen::Vector2d::Zero();
  std::vector<UsableReading> strong;       ///< readings at or above β (mapping, tracking)
  std::vector<UsableReading> fingerprint;  ///< readings at or above the fingerprint threshold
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

}  // namespace wisp::wifi
