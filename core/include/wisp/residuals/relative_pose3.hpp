#pragma once
// Factor between two SE(3) poses: visual odometry, 3-D loop closures.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "wisp/geometry.hpp"

namespace wisp {

/// Residual of a measured motion `delta` from pose a to pose b. Each pose is two parameter
/// blocks: translation [x y z] and unit quaternion [qx qy qz qw] (Eigen's order; use Ceres'
/// EigenQuaternionManifold). e = delta⁻¹ · (a⁻¹ · b) as [translation; 2·vec(quaternion)],
/// whitened by the 6×6 `sqrt_information` over [tx ty tz rx ry rz].
class RelativePose3Residual {
 public:
  static constexpr int kResiduals = 6;
  RelativePose3Residual(const Pose3& delta, const Eigen::Matrix<double, 6, 6>& sqrt_information)
      : delta_(delta), sqrt_information_(sqrt_information) {}

  template <typename T>
  bool operator()(const T* ta, const T* qa, const T* tb, const T* qb, T* residual) const {
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    using Quat = Eigen::Quaternion<T>;
    Eigen::Map<const Vec3> pa(ta), pb(tb);
    Eigen::Map<const Quat> ra(qa), rb(qb);
    const Quat ra_inv = ra.conjugate();
    const Quat r_ab = ra_inv * rb;
    const Vec3 p_ab = ra_inv * (pb - pa);
    const Quat d_inv = delta_.q.conjugate().template cast<T>();
    const Quat r_err = d_inv * r_ab;
    const Vec3 p_err = d_inv * (p_ab - delta_.t.template cast<T>());
    Eigen::Matrix<T, 6, 1> e;
    e.template head<3>() = p_err;
    // Same hemisphere as identity, so the error is continuous near 0.
    const T sign = r_err.w() < T(0) ? T(-1) : T(1);
    e.template tail<3>() = T(2) * sign * r_err.vec();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> r(residual);
    r = sqrt_information_.template cast<T>() * e;
    return true;
  }

 private:
  Pose3 delta_;
  Eigen::Matrix<double, 6, 6> sqrt_information_;
};

}  // namespace wisp
