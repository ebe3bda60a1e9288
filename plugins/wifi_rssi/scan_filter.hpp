#pragma once
// Turns a raw WiFi scan into usable readings: one per AP identity, physically plausible,
// allowed by the lists, fresh enough. Every rejection is counted so a run can report it.
#include <cstddef>
#include <limits>
#include <set>
#include <string>
#include <vector>

#include "wisp/sample.hpp"

namespace wisp::wifi {

/// One reading that survived the filter.
struct UsableReading {
  std::string ap;     ///< AP identity (BSSID, or BSSID@band when keyed by band)
  double rssi_dbm = 0;
  double age_s = 0;   ///< how long before the scan the AP was last seen (cached readings)
};

struct ScanFilterOptions {
  /// Append the band ("@2.4", "@5", "@6") to the BSSID. BSSIDs already differ per band on
  /// real routers; this is for loggers that report one BSSID for both radios.
  bool key_by_band = false;
  /// When non-empty, only these SSIDs / BSSIDs are kept.
  std::set<std::string> allow_ssids, allow_bssids;
  /// These SSIDs / BSSIDs are always dropped.
  std::set<std::string> deny_ssids, deny_bssids;
  /// Readings last seen longer ago than this are dropped (phones report cached results).
  double max_age_s = std::numeric_limits<double>::infinity();
  /// Plausible RSSI range; anything outside is a logger bug, not a weak signal.
  double min_valid_dbm = -120, max_valid_dbm = 0;
};

/// Why readings were dropped, accumulated over scans.
struct ScanIssues {
  size_t duplicates = 0;    ///< same AP twice in one scan (the strongest is kept)
  size_t out_of_range = 0;  ///< RSSI non-finite, > max_valid_dbm or < min_valid_dbm
  size_t denied = 0;        ///< removed by the allow / deny lists
  size_t stale = 0;         ///< older than max_age_s
};

class ScanFilter {
 public:
  explicit ScanFilter(ScanFilterOptions options) : options_(std::move(options)) {}
  /// The usable readings of `scan`, strongest first (ties by AP id, so runs are repeatable).
  /// `first_problem` receives a one-line description of the first anomaly of this scan.
  std::vector<UsableReading> filter(const WifiScan& scan, ScanIssues& issues,
                                    std::string* first_problem = nullptr) const;
  /// The identity of a reading's AP.
  std::string key(const WifiReading& reading) const;

 private:
  ScanFilterOptions options_;
};

/// Readings at or above `threshold_dbm` (β), keeping their order.
std::vector<UsableReading> above(const std::vector<UsableReading>& readings,
                                 double threshold_dbm);

}  // namespace wisp::wifi
