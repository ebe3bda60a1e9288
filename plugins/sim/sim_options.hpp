#pragma once
// Every key of the sim source, declared once (wisp/option_binding.hpp): the defaults are those
// of the structs below (the path's, odometry's, radio's, camera's and export's own) or of
// SimOptions where the simulator's differ.
#include <optional>
#include <string>

#include "export.hpp"
#include "odometry_model.hpp"
#include "radio.hpp"
#include "renderer.hpp"
#include "trajectory.hpp"
#include "wisp/config.hpp"

namespace wisp::sim {

struct SimOptions {
  /// The loop's waypoints (world.waypoints) are points the source reads itself.
  WaypointPath path;
  int laps = 2;
  std::optional<std::string> world_file;
  double max_duration_s = 0;  ///< 0: when the last lap ends
  double odometry_rate_hz = 50;
  OdometryNoise odometry;
  /// Random beacons around the loop (beacons.positions, when set, are read by the source).
  int beacon_count = 6;
  double beacon_margin_m = 3;
  bool range = true;
  double range_rate_hz = 2;
  double range_sigma_m = 0.1;
  double range_max_m = 30;
  double range_dropout = 0;
  double groundtruth_rate_hz = 50;
  bool groundtruth_at_frames = true;
  /// The first this many laps' ground truth also goes to stream `survey_pose`.
  int survey_laps = 0;
  bool wifi = false;
  double wifi_rate_hz = 1;
  double wifi_latency_s = 0.3;
  double wifi_scan_drop = 0.02;
  RadioOptions radio;
  double wifi_reading_drop = 0.05;  ///< into radio.reading_drop
  bool camera = false;
  double camera_rate_hz = 15;
  CameraOptions camera_options;
  /// Intrinsics the user sets; the others follow from the image size.
  std::optional<double> fx, fy, cx, cy;
  std::string color_format = "rgb";  ///< into camera_options.bgr
  std::optional<std::string> export_dir;
  ExportOptions exports;  ///< its dir is export_dir
  std::string stream_prefix;
};

Schema sim_schema();
/// Reads a validated config section (all but the waypoints and beacon positions).
SimOptions read_sim_options(const Config& config);

}  // namespace wisp::sim
