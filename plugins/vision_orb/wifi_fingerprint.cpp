#include "wifi_fingerprint.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <vector>

namespace wisp::vision {
namespace {

std::vector<std::string> strongest(const Fingerprint& f, int top_k) {
  std::vector<std::pair<double, std::string>> v;
  for (const auto& [id, rssi] : f) v.emplace_back(-rssi, id);
  std::sort(v.begin(), v.end());  // strongest first, ties by id: deterministic
  std::vector<std::string> out;
  for (size_t i = 0; i < v.size() && static_cast<int>(i) < top_k; ++i) out.push_back(v[i].second);
  return out;
}

}  // namespace

Fingerprint fingerprint_of(const WifiScan& scan) {
  Fingerprint f;
  for (const WifiReading& r : scan.readings) {
    auto [it, fresh] = f.emplace(r.bssid, r.rssi_dbm);
    if (!fresh) it->second = std::max(it->second, r.rssi_dbm);  // one value per AP
  }
  return f;
}

double fingerprint_distance_db(const Fingerprint& a, const Fingerprint& b, int top_k, double floor_dbm) {
  if (a.empty() || b.empty()) return -1;
  std::set<std::string> aps;
  for (const auto& id : strongest(a, top_k)) aps.insert(id);
  for (const auto& id : strongest(b, top_k)) aps.insert(id);
  const auto at = [&](const Fingerprint& f, const std::string& id) {
    const auto it = f.find(id);
    return it == f.end() ? floor_dbm : std::max(it->second, floor_dbm);
  };
  double sum = 0;
  for (const auto& id : aps) sum += std::pow(at(a, id) - at(b, id), 2);
  return std::sqrt(sum / static_cast<double>(aps.size()));
}

}  // namespace wisp::vision
