#pragma once
// Absolute SE(3) pose factor.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "wisp/geometry.hpp"

namespace wisp {

/// e = [t - t_fix (world frame); 2·vec(q_fix⁻¹ · q)], whitened by the 6×6 `sqrt_information`
/// over [tx ty tz rx ry rz], which may be rank deficient (position-only fixes).
class PoseFix3Residual {
 public:
  static constexpr int kResiduals = 6;
  PoseFix3Residual(const Pose3& fix, const Eigen::Matrix<double, 6, 6>& sqrt_information)
      : fix_(fix), sqrt_information_(sqrt_information) {}

  template <typename T>
  bool operator()(const T* t, const T* q, T* residual) const {
    using Vec3 = Eigen::Matrix<T, 3, 1>;
    using Quat = Eigen::Quaternion<T>;
    Eigen::Map<const Vec3> p(t);
    Eigen::Map<const Quat> r(q);
    const Quat r_err = fix_.q.conjugate().template cast<T>() * r;
    Eigen::Matrix<T, 6, 1> e;
    e.template head<3>() = p - fix_.t.template cast<T>();
    const T sign = r_err.w() < T(0) ? T(-1) : T(1);
    e.template tail<3>() = T(2) * sign * r_err.vec();
    Eigen::Map<Eigen::Matrix<T, 6, 1>> out(residual);
    out = sqrt_information_.template cast<T>() * e;
    return true;
  }

 private:
  Pose3 fix_;
  Eigen::Matrix<double, 6, 6> sqrt_information_;
};

}  // namespace wisp
