#pragma once
// Factor between two SE(2) poses: odometry, visual odometry, a planar loop closure.
#include <Eigen/Core>

#include "wisp/geometry.hpp"

namespace wisp {

/// Residual of a measured motion `delta` from pose a to pose b, both blocks [x, y, theta]:
/// e = delta⁻¹ · (a⁻¹ · b) as [x, y, wrapped theta], whitened by `sqrt_information` (3×3 over
/// [x y yaw] in a's frame). Zero when b = a · delta; the angle is wrapped, so poses on either
/// side of ±π are close.
class RelativePose2Residual {
 public:
  static constexpr int kResiduals = 3;
  RelativePose2Residual(const Pose2& delta, const Eigen::Matrix3d& sqrt_information)
      : delta_(delta), sqrt_information_(sqrt_information) {}

  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const {
    using std::cos;
    using std::sin;
    // a⁻¹ · b
    const T ca = cos(a[2]), sa = sin(a[2]);
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    const T rx = ca * dx + sa * dy;
    const T ry = -sa * dx + ca * dy;
    const T rth = b[2] - a[2];
    // delta⁻¹ · (a⁻¹ · b)
    const double cd = std::cos(delta_.theta), sd = std::sin(delta_.theta);
    const T ex = cd * (rx - delta_.x) + sd * (ry - delta_.y);
    const T ey = -sd * (rx - delta_.x) + cd * (ry - delta_.y);
    const T eth = wrap_angle(rth - T(delta_.theta));
    Eigen::Map<Eigen::Matrix<T, 3, 1>> r(residual);
    r = sqrt_information_.cast<T>() * Eigen::Matrix<T, 3, 1>(ex, ey, eth);
    return true;
  }

 private:
  Pose2 delta_;
  Eigen::Matrix3d sqrt_information_;
};

}  // namespace wisp
