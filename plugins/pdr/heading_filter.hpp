#pragma once
// The walker's heading from a phone held flat in front of the body: the yaw of the device's
// forward axis (+y, the top edge) in the East-North-Up world of the rotation vector, with the
// gyroscope carrying it between rotation-vector samples and smoothing their jitter.
#include <optional>

#include "wisp/sample.hpp"

namespace wisp::pdr {

struct HeadingFilterOptions {
  /// Time constant with which the heading follows the rotation vector's yaw, s; in between the
  /// gyroscope's rate about the world's vertical integrates. 0: the rotation vector alone.
  double gyro_time_constant_s = 30.0;
  /// Walking direction minus the device's forward axis, rad (counter-clockwise). 0 for a phone
  /// held flat and pointing ahead; a relative-motion estimator never sees a constant offset.
  double offset_rad = 0.0;
};

class HeadingFilter {
 public:
  explicit HeadingFilter(const HeadingFilterOptions& options = {}) : o_(options) {}

  /// Adds one IMU sample (any of its parts may be missing).
  void add(double t, const ImuSample& imu);
  /// Forgets the state (after a gap in the samples).
  void reset() { has_ = false; }
  bool ready() const { return has_; }
  /// Walking heading, rad, counter-clockwise from east, unwrapped (continuous over turns).
  double heading() const { return yaw_ + o_.offset_rad; }
  /// The latest orientation seen, for turning device axes into world axes.
  const std::optional<Eigen::Quaterniond>& orientation() const { return orientation_; }

  /// Yaw of the device's +y axis in the world, rad; nullopt when that axis is near vertical.
  static std::optional<double> forward_yaw(const Eigen::Quaterniond& device_to_world);

 private:
  HeadingFilterOptions o_;
  bool has_ = false;
  double yaw_ = 0, last_t_ = 0;
  std::optional<Eigen::Quaterniond> orientation_;
};

/// a - b wrapped to [-π, π).
double angle_difference(double a, double b);

}  // namespace wisp::pdr
