#pragma once
// A map of known landmarks (access points, beacons) for localisation on a given map: the same
// file for every backend, so graph, EKF and particle filter see the same map.
#include <cmath>
#include <string>
#include <vector>

#include "wisp/estimate.hpp"

namespace wisp {

/// Reads a CSV with a header line naming its columns (any order, '#' lines and blank lines
/// skipped): the identity as `id`, `ap_id` or `bssid`; the position as `x`/`x_m`, `y`/`y_m`
/// and optionally `z`/`z_m` (metres); optionally `p0_dbm` and `eta` (an AP's path loss; NaN
/// when absent: a beacon). wifi_rssi's aps.csv (`save_map`) and the simulator's exported
/// aps.csv are both such files. A missing column, a malformed number or a repeated id is a
/// DataError naming file:line.
std::vector<LandmarkEstimate> read_landmark_map(const std::string& path);

/// Whether an entry of such a map is an AP (it gives a path loss) rather than a beacon.
inline bool is_access_point(const LandmarkEstimate& l) {
  return std::isfinite(l.p0_dbm) || std::isfinite(l.eta);
}

}  // namespace wisp
