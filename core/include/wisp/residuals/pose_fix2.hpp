#pragma once
// Absolute SE(2) pose factor: a WiFi tracking fix, a prior on the first pose.
#include <Eigen/Core>

#include "wisp/geometry.hpp"

namespace wisp {

/// e = [x - x_fix, y - y_fix, wrap(theta - theta_fix)] (world frame), whitened by the 3×3
/// `sqrt_information`, which may be rank deficient (a WiFi fix leaves theta free).
class PoseFix2Residual {
 public:
  static constexpr int kResiduals = 3;
  PoseFix2Residual(const Pose2& fix, const Eigen::Matrix3d& sqrt_information)
      : fix_(fix), sqrt_information_(sqrt_information) {}

  template <typename T>
  bool operator()(const T* pose, T* residual) const {
    const Eigen::Matrix<T, 3, 1> e(pose[0] - T(fix_.x), pose[1] - T(fix_.y),
                                   wrap_angle(pose[2] - T(fix_.theta)));
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = sqrt_information_.cast<T>() * e;
    return true;
  }

 private:
  Pose2 fix_;
  Eigen::Matrix3d sqrt_information_;
};

}  // namespace wisp
