#pragma once
// Every key of the vision_orb sensor, declared once (wisp/option_binding.hpp): the defaults
// are the tracker's, ICP's and loop detector's own, or VisionOrbOptions' where the plugin's
// differ.
#include <optional>
#include <string>
#include <vector>

#include "depth_fallback.hpp"
#include "loop_detector.hpp"
#include "loop_gate.hpp"
#include "tracker.hpp"
#include "wisp/config.hpp"

namespace wisp::vision {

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
  DepthFallbackOptions depth_fallback;
  /// Loop closure: the detector, then the WiFi fixes' and fingerprints' gates.
  bool loop = false;
  std::optional<std::string> vocabulary;
  LoopDetectorOptions loop_detector;
  LoopGateOptions loop_gate;  ///< its `fingerprints` is set when wifi_stream is
  std::optional<std::string> wifi_stream;
  std::optional<std::string> truth_stream;  ///< scoring only
  double true_radius_m = 2;
  std::string self_test = "none";
};

Schema vision_orb_schema();
/// Reads a validated config section.
VisionOrbOptions read_vision_orb_options(const Config& config);

}  // namespace wisp::vision
