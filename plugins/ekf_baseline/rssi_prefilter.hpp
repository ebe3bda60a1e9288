#pragma once
// The seed paper's RSSI pre-filter: between two readings of one AP the robot moved a distance
// s, so the range to the AP changed by at most s; a reading whose range lies outside
// [d_prev − s, d_prev + s] is clamped into it ("total approach / total moving away").
#include <map>
#include <string>

#include "wisp/residuals/rssi.hpp"

namespace wisp::ekf {

class RssiPrefilter {
 public:
  explicit RssiPrefilter(const PathLoss& model, double slack_m) : model_(model), slack_m_(slack_m) {}
  /// Records the odometry distance driven since the previous call.
  void moved(double distance_m);
  /// The (possibly clamped) RSSI of a reading of `ap`; counts clamps.
  double filter(const std::string& ap, double rssi_dbm);
  size_t clamped() const { return clamped_; }

 private:
  struct Last {
    double range_m;
    double odometer_m;
  };
  PathLoss model_;
  double slack_m_;  // allowance for the model's own error
  double odometer_m_ = 0;
  std::map<std::string, Last> last_;
  size_t clamped_ = 0;
};

}  // namespace wisp::ekf
