#include "heading_filter.hpp"

#include <cmath>

namespace wisp::pdr {

double angle_difference(double a, double b) {
  double d = std::fmod(a - b + M_PI, 2.0 * M_PI);
  if (d < 0) d += 2.0 * M_PI;
  return d - M_PI;
}

std::optional<double> HeadingFilter::forward_yaw(const Eigen::Quaterniond& q) {
  const Eigen::Vector3d forward = q * Eigen::Vector3d::UnitY();
  // Within ~8° of vertical the horizontal direction is noise.
  if (std::hypot(forward.x(), forward.y()) < 0.15) return std::nullopt;
  return std::atan2(forward.y(), forward.x());
}

void HeadingFilter::add(double t, const ImuSample& in) {
  // A non-finite part (a broken device or source) is left out rather than poisoning the yaw.
  ImuSample imu = in;
  if (imu.gyroscope && !imu.gyroscope->allFinite()) imu.gyroscope.reset();
  if (imu.orientation && !imu.orientation->coeffs().allFinite()) imu.orientation.reset();
  if (!std::isfinite(t)) return;
  const double dt = has_ ? t - last_t_ : 0.0;
  // Gyroscope: the rate about the world's vertical, through the last known orientation.
  if (has_ && dt > 0 && imu.gyroscope && orientation_)
    yaw_ += (*orientation_ * *imu.gyroscope).z() * dt;
  if (imu.orientation) orientation_ = *imu.orientation;
  const std::optional<double> measured =
      imu.orientation ? forward_yaw(*imu.orientation) : std::nullopt;
  if (measured) {
    if (!has_) {
      yaw_ = *measured;
      has_ = true;
    } else {
      const bool gyro = imu.gyroscope.has_value() && o_.gyro_time_constant_s > 0;
      const double k = gyro ? dt / (o_.gyro_time_constant_s + dt) : 1.0;
      yaw_ += k * angle_difference(*measured, yaw_);
    }
  }
  if (has_) last_t_ = t;
}

}  // namespace wisp::pdr
