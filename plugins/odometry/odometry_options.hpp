#pragma once
// Every key of the odometry sensor, declared once (wisp/option_binding.hpp).
#include "wisp/config.hpp"

namespace wisp::odometry {

/// The random-walk noise model of one increment.
struct OdometryOptions {
  double noise_trans = 0.02;      ///< m/sqrt(m): after 1 m driven
  double noise_rot = 0.02;        ///< rad/sqrt(rad): after turning 1 rad
  double noise_rot_per_m = 0.005; ///< rad/sqrt(m): after 1 m driven
  /// Floors of an increment's standard deviations (invertible when standing still).
  double min_sigma_m = 0.001;
  double min_sigma_rad = 0.001;
  int every_n = 1;  ///< one measurement every n samples
};

Schema odometry_schema();
/// Reads a validated config section.
OdometryOptions read_odometry_options(const Config& config);

}  // namespace wisp::odometry
