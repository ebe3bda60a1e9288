#pragma once
// One Indoor Location Competition 2.0 path file (one walk): its WiFi scans and its ground-truth
// waypoints, as written, before any selection or time shift.
#include <cstdint>
#include <string>
#include <vector>

#include "wisp/sample.hpp"
#include "wisp/wifi_scan_checks.hpp"

namespace wisp::ilc {

/// One scan: every TYPE_WIFI line sharing a first-column timestamp.
struct RawScan {
  int64_t t_ms = 0;
  WifiScan scan;
};

/// The IMU lines (TYPE_ACCELEROMETER, TYPE_GYROSCOPE, TYPE_ROTATION_VECTOR) that share one
/// first-column time, merged into one sample.
struct ImuRecord {
  int64_t t_ms = 0;
  ImuSample imu;
};

/// A TYPE_WAYPOINT line: where the walker was at t_ms, metres in the floor's frame.
struct Waypoint {
  int64_t t_ms = 0;
  double x = 0, y = 0;
};

struct PathFile {
  std::string path;
  std::vector<RawScan> scans;        ///< in time order, already checked (check_wifi_scan)
  std::vector<Waypoint> waypoints;   ///< in time order
  std::vector<ImuRecord> imu;        ///< in time order; empty when the file has no IMU lines
  size_t stale_readings = 0;         ///< dropped: last seen more than max_age_s before the scan
  size_t empty_scans = 0;            ///< dropped: no reading left after the checks
  size_t ignored_lines = 0;          ///< lines of other types (magnetometer, ...) skipped
};

struct PathFileOptions {
  /// A reading whose AP was last seen more than this before the scan is a cached result of an
  /// earlier scan, at another place: dropped.
  double max_age_s = 5.0;
};

/// Reads one path file. Malformed lines, and times that go backwards among the lines of one
/// type, are DataErrors naming file:line; `counts` accumulates the scan checks.
PathFile read_path_file(const std::string& path, const PathFileOptions& options,
                        WifiScanCounts& counts);

/// Linear interpolation of the waypoints at t_ms; false when t_ms is outside their span.
bool interpolate_waypoints(const std::vector<Waypoint>& waypoints, int64_t t_ms, double& x,
                           double& y);

}  // namespace wisp::ilc
