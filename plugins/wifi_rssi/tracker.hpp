#pragma once
// WiFi tracking, the paper's Algorithm 2: with the AP map fixed, the receiver's position from
// one scan by Levenberg-Marquardt, with its covariance and the smallest eigenvalue of JᵀJ
// (how well the scan's geometry fixes the position).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ap_mapper.hpp"
#include "scan_filter.hpp"

namespace wisp::wifi {

struct TrackerOptions {
  RssiModelOptions model;
  int min_aps = 3;           ///< fewer mapped APs in a scan: no fix (a position needs three)
  int max_iterations = 30;
  int init_strongest = 4;    ///< the initial guess is the power-weighted centroid of these APs
  /// The previous fix is tried as a second starting point when it is at most this old.
  double previous_max_age_s = 5.0;
};

struct TrackResult {
  bool ok = false;        ///< false: too few mapped APs or a failed solve; nothing else is set
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  Eigen::Matrix2d information = Eigen::Matrix2d::Zero();  ///< JᵀJ (whitened), 1/m²
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero();   ///< its inverse, m²
  double min_eigenvalue = 0;  ///< of JᵀJ; 0 when not ok
  int aps_used = 0;           ///< readings of mapped APs in the scan
  double rms_db = 0;          ///< RMS of the raw residuals at the solution
};

class Tracker {
 public:
  explicit Tracker(TrackerOptions options) : options_(std::move(options)) {}
  /// Locates one scan. `previous` (with its time) and `extra_guess` are further starting
  /// points; the solution with the lowest cost wins.
  TrackResult locate(const std::vector<UsableReading>& scan,
                     const std::map<std::string, ApEstimate>& aps, double t,
                     const std::optional<Eigen::Vector2d>& extra_guess = std::nullopt);
  /// Forgets the previous fix (e.g. at the start of a new walk).
  void reset() { previous_.reset(); }

 private:
  TrackerOptions options_;
  std::optional<std::pair<double, Eigen::Vector2d>> previous_;
};

}  // namespace wisp::wifi
