#include "rssi_prefilter.hpp"

#include <algorithm>
#include <cmath>

namespace wisp::ekf {

void RssiPrefilter::moved(double distance_m) { odometer_m_ += std::abs(distance_m); }

double RssiPrefilter::filter(const std::string& ap, double rssi_dbm) {
  const double range = range_from_rssi(rssi_dbm, model_);
  auto it = last_.find(ap);
  if (it == last_.end()) {
    last_[ap] = {range, odometer_m_};
    return rssi_dbm;
  }
  const double s = odometer_m_ - it->second.odometer_m + slack_m_;
  const double lo = std::max(it->second.range_m - s, model_.d0_m * 1e-3);
  const double hi = it->second.range_m + s;
  const double clamped = std::clamp(range, lo, hi);
  it->second = {clamped, odometer_m_};
  if (clamped == range) return rssi_dbm;
  ++clamped_;
  return path_loss_dbm(model_.p0_dbm, model_.eta, clamped, model_.d0_m);
}

}  // namespace wisp::ekf
