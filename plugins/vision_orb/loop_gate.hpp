#pragma once
// The radio's say on a verified loop: two keyframes the detector matched are the same place
// only if WiFi does not contradict it. Two checks, each optional: the WiFi fixes nearest the two
// keyframes must agree with the loop's motion within a χ²(2) gate (metre-level fixes tell
// places far apart), and the two keyframes' scans must be alike over their strongest APs
// (places too near for the fixes to tell apart are not too near for their radio: path loss is
// steep near an AP).
// Without WiFi near a keyframe the fix check is skipped and counted, never failed.
#include <cstddef>
#include <deque>
#include <optional>
#include <utility>
#include <Eigen/Core>

#include "motion_error.hpp"
#include "wifi_fingerprint.hpp"
#include "wisp/plugin.hpp"

namespace wisp::vision {

struct LoopGateOptions {
  /// Check the loop against the WiFi fixes the sensor observes (PoseFix of other sensors).
  bool wifi_gate = true;
  /// The gate on the squared Mahalanobis distance of the fixes' disagreement (2 dof).
  double wifi_chi2 = kChi2Quantile99[2];
  /// A fix or scan counts for a keyframe when it is at most this far from it in time.
  double max_dt_s = 1.5;
  /// Check the keyframes' WiFi scans (off when no scan stream is given).
  bool fingerprints = false;
  /// Largest RMS difference (dB) of two keyframes' fingerprints still called one place.
  double fingerprint_max_db = 20;
  /// Strongest APs of each scan compared, and the RSSI an AP one scan missed counts at.
  int fingerprint_top_k = 10;
  double fingerprint_floor_dbm = -95;
};

/// What the gate says of one loop, with what it measured (for the loops' scoring).
struct LoopVerdict {
  enum class Kind { kAccepted, kRejectedWifi, kRejectedFingerprint } kind = Kind::kAccepted;
  /// The fingerprints' distance, when both keyframes had a scan and that check is on.
  std::optional<double> fingerprint_db;
  bool accepted() const { return kind == Kind::kAccepted; }
};

/// Not thread-safe: one per sensor, fed and asked from its `process`/`observe` (one thread).
class LoopGate {
 public:
  explicit LoopGate(const LoopGateOptions& o) : o_(o) {}

  /// A WiFi fix: position [x, y] and its covariance (positive definite).
  void add_fix(double t, const Eigen::Vector2d& p, const Eigen::Matrix2d& covariance);
  void add_scan(double t, const WifiScan& scan);
  /// The fixes are checked (the offset check() takes is then used).
  bool checks_fixes() const { return o_.wifi_gate; }

  /// The loop from keyframe a (time t_a) to b (t_b): `offset` is b's position seen from a in
  /// the world's axes (the loop's translation turned by a's heading), `offset_covariance` its
  /// planar covariance. Counts its verdict in the metrics.
  LoopVerdict check(double t_a, double t_b, const Eigen::Vector2d& offset,
                    const Eigen::Matrix2d& offset_covariance);

  /// loop.rejected_wifi, loop.unchecked_no_wifi and (with fingerprints) loop.rejected_fingerprint.
  void put_metrics(Metrics& m) const;

 private:
  struct Fix {
    double t;
    Eigen::Vector2d p;
    Eigen::Matrix2d covariance;
  };
  const Fix* fix_near(double t) const;
  const Fingerprint* fingerprint_near(double t) const;

  LoopGateOptions o_;
  std::deque<Fix> fixes_;                                     ///< every fix seen, by time
  std::deque<std::pair<double, Fingerprint>> fingerprints_;  ///< every scan's, by time
  size_t rejected_wifi_ = 0, unchecked_ = 0, rejected_fingerprint_ = 0;
};

}  // namespace wisp::vision
