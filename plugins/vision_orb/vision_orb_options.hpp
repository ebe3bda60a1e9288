#pragma once
// Every key of the vision_orb sensor, declared once (wisp/option_binding.hpp): the defaults
// are the tracker's, ICP's and loop detector's own, or VisionOrbOptions' where the plugin's
// differ.
#include <optional>
#include <string>
#include <vector>

#include "depth_icp.hpp"
#include "loop_detector.hpp"
#include "tracker.hpp"
#include "wisp/config.hpp"

namespace wisp::vision {

/// The 99 % quantiles of χ² by degrees of freedom (0 to 6).
inline constexpr double kChi2Quantile99[] = {0, 6.635, 9.210, 11.345, 13.277, 15.086, 16.812};

struct VisionOrbOptions {
  /// ORB, depth, matching, tracking, keyframes, map, BA, PnP, relocalisation; its seed is the
  /// instance's, set by the sensor.
  TrackerOptions tracker;
  int depth_edge_radius_px = 2;      ///< into tracker.depth (whose own default is off)
  std::string ba_mode = "inline";    ///< into tracker.background_ba
  std::optional<std::vector<double>> depth_intrinsics;  ///< [fx, fy, cx, cy]
  std::vector<double> depth_extrinsic = {0, 0, 0, 0, 0, 0};  ///< [tx, ty, tz, rx, ry, rz]
  std::vector<double> body_from_camera = {0, 0, 0, 0, 0, 0};
  bool optical_forward = false;
  std::string emit = "frames";  ///< frames, keyframes or both
  /// The measurements' covariance: the pose optimisation's scaled, with floors, and a lost
  /// frame's guess.
  double covariance_scale = 1;
  double min_sigma_m = 0.002, min_sigma_rad = 0.002;
  double lost_sigma_m = 1, lost_sigma_rad = 1;
  std::string lost_growth = "random_walk";
  bool lost_from_tracking = false;
  bool lost_unconfirmed_floor = false;
  /// The depth fallback.
  bool icp = false;
  DepthIcpOptions icp_options;
  double icp_information_scale = 0.01;
  bool icp_calibrate = false;
  /// Loop closure: the detector, then the WiFi fixes' and fingerprints' gates.
  bool loop = false;
  std::optional<std::string> vocabulary;
  LoopDetectorOptions loop_detector;
  bool wifi_gate = true;
  double wifi_chi2 = kChi2Quantile99[2];
  double wifi_max_dt_s = 1.5;
  std::optional<std::string> wifi_stream;
  double fingerprint_max_db = 20;
  int fingerprint_top_k = 10;
  double fingerprint_floor_dbm = -95;
  std::optional<std::string> truth_stream;  ///< scoring only
  double true_radius_m = 2;
  std::string self_test = "none";
};

Schema vision_orb_schema();
/// Reads a validated config section.
VisionOrbOptions read_vision_orb_options(const Config& config);

}  // namespace wisp::vision
