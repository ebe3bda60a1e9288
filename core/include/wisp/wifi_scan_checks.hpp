#pragma once
// The checks every WiFi dataset reader applies to a scan before yielding it, so all readers
// agree on what a clean scan is: BSSIDs lower-case, RSSI within a physical range, one reading
// per BSSID.
#include <cstddef>
#include <string>

#include "wisp/sample.hpp"

namespace wisp {

/// Plausible RSSI, dBm: a reading above 0 or below -120 is a logging error, not a signal.
inline constexpr double kMinPlausibleRssiDbm = -120.0;
inline constexpr double kMaxPlausibleRssiDbm = 0.0;

/// What check_wifi_scan() removed, summed over the scans of a source (for its metrics()).
struct WifiScanCounts {
  size_t scans = 0;                 ///< scans checked
  size_t readings = 0;              ///< readings kept
  size_t rssi_out_of_range = 0;     ///< dropped: RSSI > 0 or < -120 dBm
  size_t duplicate_bssid = 0;       ///< dropped: a weaker reading of a BSSID already in the scan
};

/// Lower-cases BSSIDs, drops readings with implausible RSSI and, of readings sharing a BSSID,
/// keeps the strongest (the first on a tie). Kept readings stay in input order.
void check_wifi_scan(WifiScan& scan, WifiScanCounts& counts);

/// `text` in lower case (ASCII).
std::string to_lower_ascii(std::string text);

}  // namespace wisp
