#pragma once
// WiFi fingerprints of keyframes, for gating loop closures on what the radio heard rather than
// on where WiFi tracking put the robot: two places ~15 m apart are hard to tell by metre-level
// fixes, but their strongest APs differ by many dB (path loss is steep near an AP).
#include <deque>
#include <map>
#include <string>

#include "wisp/sample.hpp"

namespace wisp::vision {

/// One scan: RSSI (dBm) by AP identity (BSSID).
using Fingerprint = std::map<std::string, double>;

Fingerprint fingerprint_of(const WifiScan& scan);

/// RMS difference (dB) over the union of the `top_k` strongest APs of each fingerprint; an AP
/// one of them did not hear counts at `floor_dbm`. Negative when either is empty.
double fingerprint_distance_db(const Fingerprint& a, const Fingerprint& b, int top_k, double floor_dbm);

}  // namespace wisp::vision
