#pragma once
// Errors of a motion against another, and their robust scale: what the guess's error model
// (guess_error) and ICP's calibration (depth_icp) both measure.
#include <algorithm>
#include <cstddef>
#include <vector>

#include "wisp/geometry.hpp"

namespace wisp::vision {

/// Median of χ²(1): a robust variance of a zero-mean Gaussian is median(e²) over this.
constexpr double kChi2MedianOneDof = 0.45493642311957283;

/// The 99 % quantiles of χ² by degrees of freedom (0 to 6): the gates on a motion's error.
inline constexpr double kChi2Quantile99[] = {0, 6.635, 9.210, 11.345, 13.277, 15.086, 16.812};

/// [translation, rotation vector] of a small motion `d`.
inline Vector6d log_of(const Eigen::Isometry3d& d) {
  const Eigen::AngleAxisd aa(d.rotation());
  Vector6d r;
  r << d.translation(), aa.angle() * aa.axis();
  return r;
}

/// The right-perturbation coordinates of `T` around `base`: log_of(base⁻¹ T) (the small-motion
/// approximation the prior needs; an error against a reference).
inline Vector6d right_difference(const Eigen::Isometry3d& base, const Eigen::Isometry3d& T) {
  return log_of(base.inverse() * T);
}

/// The upper median of `v` (reordered); `v` must not be empty.
inline double median_in_place(std::vector<double>& v) {
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace wisp::vision
