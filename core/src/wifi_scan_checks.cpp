#include "wisp/wifi_scan_checks.hpp"

#include <unordered_map>

namespace wisp {

std::string to_lower_ascii(std::string text) {
  for (char& c : text)
    if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
  return text;
}

void check_wifi_scan(WifiScan& scan, WifiScanCounts& counts) {
  std::vector<WifiReading> kept;
  kept.reserve(scan.readings.size());
  std::unordered_map<std::string, size_t> index;  // bssid -> position in kept
  for (WifiReading& r : scan.readings) {
    if (!(r.rssi_dbm >= kMinPlausibleRssiDbm && r.rssi_dbm <= kMaxPlausibleRssiDbm)) {
      ++counts.rssi_out_of_range;
      continue;
    }
    r.bssid = to_lower_ascii(std::move(r.bssid));
    const auto [it, inserted] = index.emplace(r.bssid, kept.size());
    if (inserted) {
      kept.push_back(std::move(r));
      continue;
    }
    ++counts.duplicate_bssid;
    if (r.rssi_dbm > kept[it->second].rssi_dbm) kept[it->second] = std::move(r);
  }
  scan.readings = std::move(kept);
  ++counts.scans;
  counts.readings += scan.readings.size();
}

}  // namespace wisp
