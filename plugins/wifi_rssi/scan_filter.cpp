#include "scan_filter.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <sstream>

namespace wisp::wifi {

std::string ScanFilter::key(const WifiReading& r) const {
  if (!options_.key_by_band || r.frequency_mhz <= 0) return r.bssid;
  const double f = r.frequency_mhz;
  const char* band = f < 3000 ? "2.4" : (f < 5925 ? "5" : "6");
  return r.bssid + "@" + band;
}

std::vector<UsableReading> ScanFilter::filter(const WifiScan& scan, ScanIssues& issues,
                                              std::string* first_problem) const {
  auto note = [&](const std::string& what) {
    if (first_problem && first_problem->empty()) *first_problem = what;
  };
  std::map<std::string, UsableReading> best;  // ordered: deterministic output
  for (const auto& r : scan.readings) {
    if (!std::isfinite(r.rssi_dbm) || r.rssi_dbm > options_.max_valid_dbm ||
        r.rssi_dbm < options_.min_valid_dbm) {
      ++issues.out_of_range;
      std::ostringstream m;
      m << "BSSID " << r.bssid << " has RSSI " << r.rssi_dbm << " dBm, outside ["
        << options_.min_valid_dbm << ", " << options_.max_valid_dbm << "]: dropped";
      note(m.str());
      continue;
    }
    if ((!options_.allow_ssids.empty() && !options_.allow_ssids.count(r.ssid)) ||
        (!options_.allow_bssids.empty() && !options_.allow_bssids.count(r.bssid)) ||
        options_.deny_ssids.count(r.ssid) || options_.deny_bssids.count(r.bssid)) {
      ++issues.denied;
      continue;
    }
    if (r.age_s > options_.max_age_s) {
      ++issues.stale;
      continue;
    }
    const std::string k = key(r);
    auto [it, inserted] = best.emplace(k, UsableReading{k, r.rssi_dbm, r.age_s});
    if (!inserted) {
      ++issues.duplicates;
      std::ostringstream m;
      m << "AP " << k << " appears more than once in one scan (" << it->second.rssi_dbm
        << " and " << r.rssi_dbm << " dBm): keeping the strongest";
      note(m.str());
      if (r.rssi_dbm > it->second.rssi_dbm) it->second = UsableReading{k, r.rssi_dbm, r.age_s};
    }
  }
  std::vector<UsableReading> out;
  out.reserve(best.size());
  for (const auto& [k, v] : best) out.push_back(v);
  std::stable_sort(out.begin(), out.end(), [](const UsableReading& a, const UsableReading& b) {
    return a.rssi_dbm > b.rssi_dbm;
  });
  return out;
}

std::vector<UsableReading> above(const std::vector<UsableReading>& readings,
                                 double threshold_dbm) {
  std::vector<UsableReading> out;
  for (const auto& r : readings)
    if (r.rssi_dbm >= threshold_dbm) out.push_back(r);
  return out;
}

}  // namespace wisp::wifi
