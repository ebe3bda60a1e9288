#pragma once
// Every key of the wifi_rssi sensor, declared once (wisp/option_binding.hpp): the defaults are
// those of the structs below (the mapper's, tracker's, radio map's and model's own).
#include <optional>
#include <string>
#include <vector>

#include "ap_mapper.hpp"
#include "gp_options.hpp"
#include "model.hpp"
#include "radio_map.hpp"
#include "tracker.hpp"
#include "wisp/config.hpp"

namespace wisp::wifi {

struct WifiRssiOptions {
  /// `groundtruth` (the survey stream's poses map, the other scans are tracked) or
  /// `estimator` (every scan is tracked, then mapped at the estimator's pose).
  std::string pose_source = "groundtruth";
  std::string survey_stream = "survey_pose";
  /// Held-out ground truth: scoring only.
  std::string truth_stream = "groundtruth";
  double survey_max_dt_s = 0.05;  ///< a scan this close to a survey pose is a mapping scan
  /// Noise added to the survey poses (emulated visual odometry): drift per sqrt metre, white
  /// noise, and the gap that starts a new walk.
  double survey_drift_m_per_sqrt_m = 0.0;
  double survey_sigma_m = 0.0;
  double survey_reset_gap_s = 8.0;
  double rssi_threshold_dbm = -60.0;  ///< β
  /// Initial AP position: `mean` or `rssi_weighted_mean`; read into mapping.rssi_weighted_init.
  std::string init = "mean";
  /// The scan filter; the lists become its sets.
  bool key_by_band = false;
  std::vector<std::string> allow_ssids, deny_ssids, allow_bssids, deny_bssids;
  double max_age_s = 1e9;
  bool strict = false;  ///< data anomalies are errors, not counted warnings
  std::string model_kind = "log_distance";
  GpOptions gp;
  /// The radio model of mapper and tracker; its floor plan is loaded from floor_plan_file.
  RssiModelOptions model;
  std::optional<std::string> floor_plan_file;
  double wall_loss_db = 3.0;
  bool estimate_wall_loss = true;  ///< from the mapping readings (wall_loss_estimate.hpp)
  /// Floor plan whose walkable area holds a GP fix (GpLocatorOptions::walkable).
  std::optional<std::string> walkable_area_file;
  ApMapperOptions mapping;  ///< its model is `model`
  bool map_at_last_seen = false;
  bool map_follow_estimator = false;  ///< mapping.follow_estimator
  double tracking_max_age_s = 1e9;
  int update_every = 1;
  TrackerOptions tracking;  ///< its model is `model`
  bool wknn_start = false;
  double min_eigenvalue = 0.0;
  double information_scale = 1.0;
  std::string fix = "model";  ///< model, wknn or both
  bool calibrate = false;
  bool self_calibrate = false;
  int self_calibrate_min_fixes = 20;
  double wknn_sigma_floor_m = 1.0;
  bool emit_rssi = false;
  bool rssi_every_scan = false;
  bool fingerprints = true;
  double fingerprint_rssi_threshold_dbm = -120.0;
  double fingerprint_max_age_s = 1e9;
  RadioMapOptions fingerprint;
  std::optional<std::string> save_map, load_map, estimates_file;
  int report_aps = 10;
  std::optional<std::vector<double>> truth_ap;
  double score_max_dt_s = 0.05;
};

Schema wifi_rssi_schema();
/// Reads a validated config section; the floor plan is not loaded here.
WifiRssiOptions read_wifi_rssi_options(const Config& config);

}  // namespace wisp::wifi
