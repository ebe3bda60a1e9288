#pragma once
// The plain WiFi log format of wifi_csv (one reading a line: t,bssid,rssi_dbm,freq_mhz, plus
// optional ssid and age_s columns) and its TUM ground-truth file.
#include <string>
#include <vector>

#include "wisp/estimate.hpp"
#include "wisp/sample.hpp"
#include "wisp/wifi_scan_checks.hpp"

namespace wisp::wifi_csv {

struct TimedScan {
  double t = 0;
  WifiScan scan;
};

/// Reads the CSV: consecutive lines with the same t form one scan. A missing or unknown header
/// column, a short line, a non-number or t going backwards is a DataError naming file:line.
std::vector<TimedScan> read_wifi_csv(const std::string& path, WifiScanCounts& counts,
                                     size_t& empty_scans);

/// Reads a TUM trajectory (t tx ty tz qx qy qz qw; '#' comments), in time order.
Trajectory read_tum(const std::string& path);

/// The pose at t, linear in position and spherical-linear in orientation; false outside the
/// trajectory's span.
bool interpolate_pose(const Trajectory& trajectory, double t, Pose3& pose);

}  // namespace wisp::wifi_csv
