#pragma once
// One herolab robot log (DatasetN.datalog of herolab-uga/indoor-rssi-mobile-robot): a header
// line, then one whitespace-separated row per step.
#include <array>
#include <string>
#include <vector>

#include "wisp/geometry.hpp"

namespace wisp::herolab {

/// Antennas in column order: upper left, upper right, lower left, lower right, centre.
inline constexpr size_t kAntennas = 5;

struct DatalogRow {
  double t = 0;                            ///< temp_sec + temp_nsec · 1e-9
  Pose3 pose;                              ///< robot_pos_x/y (z = 0), robot_w_x/y/z/w
  std::array<double, kAntennas> filtered;  ///< UL..C_level: filtered signal level, 0–100
  std::array<double, kAntennas> raw;       ///< UL..C_level_a: RSSI, dBm
};

/// Reads a datalog. A missing header, a short row, a non-number, a zero quaternion or a time
/// going backwards is a DataError naming file:line and the column.
std::vector<DatalogRow> read_datalog(const std::string& path);

}  // namespace wisp::herolab
