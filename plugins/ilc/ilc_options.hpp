#pragma once
// Every key of the ilc source, declared once (wisp/option_binding.hpp).
#include <optional>
#include <string>

#include "odometry_emulation.hpp"
#include "path_file.hpp"
#include "walk_selection.hpp"
#include "wisp/config.hpp"

namespace wisp::ilc {

struct IlcOptions {
  std::string path;  ///< folder of path files (required)
  WalkKeys walks;
  double walk_gap_s = 10;  ///< each walk after the first starts this long after the previous
  PathFileOptions path_file;
  /// floor_info.json; default: <path>/../floor_info.json when it exists.
  std::optional<std::string> floor_info;
  std::string stream_prefix;
  std::string imu = "all";  ///< IMU of `all` walks, of the `test` walks, or `none`
  bool waypoint_stream = false;
  /// Odometry emulated from the ground truth (experiments only).
  bool odometry = false;
  double odometry_rate_hz = 2;
  OdometryNoise odometry_noise;
  std::optional<std::string> reference_map;
};

Schema ilc_schema();
/// Reads a validated config section.
IlcOptions read_ilc_options(const Config& config);

}  // namespace wisp::ilc
