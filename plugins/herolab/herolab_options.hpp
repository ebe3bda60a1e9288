#pragma once
// Every key of the herolab source, declared once (wisp/option_binding.hpp).
#include <cstdint>
#include <string>
#include <vector>

#include "wisp/config.hpp"

namespace wisp::herolab {

struct HerolabOptions {
  std::string file;          ///< the datalog (required)
  std::string role = "both";  ///< where each scan's ground truth goes: map, test or both
  /// raw (dBm) or filtered (levels 0-100, mapped to dBm by scale and offset).
  std::string rssi = "raw";
  double filtered_scale_db = 0.4225;
  double filtered_offset_dbm = -70.55;
  std::vector<int64_t> antennas = {1, 2, 3, 4, 5};
  bool odom = true;
  /// Noise of the odometry integrated from the ground truth (random walks).
  double odom_noise_trans = 0;
  double odom_noise_rot = 0;
  double odom_noise_rot_per_m = 0;
  std::string stream_prefix;
};

Schema herolab_schema();
/// Reads a validated config section.
HerolabOptions read_herolab_options(const Config& config);

}  // namespace wisp::herolab
