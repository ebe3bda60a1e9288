#pragma once
// Every key of the EKF baseline, declared once (wisp/option_binding.hpp).
#include <optional>
#include <string>

#include "wisp/config.hpp"
#include "wisp/residuals/rssi.hpp"

namespace wisp::ekf {

struct EkfOptions {
  /// Standard deviations of the first pose (the start defines the frame).
  double initial_sigma_xy_m = 0.001;
  double initial_sigma_theta_rad = 0.001;
  /// Random-walk noise per sqrt(second) while no odometry drives the prediction.
  double process_sigma_xy_m = 0.5;
  double process_sigma_theta_rad = 0.1;
  /// P(d0) of every AP (the prior mean when estimate_p0), the global η, and d0.
  PathLoss path_loss{-40.0, 2.0, 1.0};
  double min_distance_m = 0.5;  ///< distance floor of the RSSI model
  bool estimate_p0 = false;     ///< each AP's P(d0) in the state
  double p0_prior_sigma_db = 5.0;
  double ap_height_m = 0.0;
  /// When a new landmark is trilaterated from its buffered readings.
  int landmark_min_observations = 5;
  double landmark_min_baseline_m = 1.0;
  double landmark_min_spread_m = 1.0;
  double landmark_max_init_dop = 3.0;
  /// Mahalanobis gate; 1 disables it.
  double gate_probability = 0.999;
  /// The odometry-bounded RSSI pre-filter, and its allowance for the model's own error.
  bool prefilter = true;
  double prefilter_slack_m = 1.0;
  /// Known landmarks from a CSV (map.landmarks, a list of maps, the estimator reads itself).
  std::optional<std::string> map_file;
  /// Prior of the known landmarks' positions; 0 holds them fixed.
  double map_sigma_m = 0.0;
};

Schema ekf_schema();
/// Reads a validated config section.
EkfOptions read_ekf_options(const Config& config);

}  // namespace wisp::ekf
