#pragma once
// Pinhole reprojection factors of a world point seen by a camera (visual SLAM front ends).
// The camera pose is camera-to-world, [t (3), q (4, Eigen x y z w order)], as every wisp pose.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace wisp {

/// Pinhole intrinsics of the residuals (pixels).
struct PinholeModel {
  double fx = 0, fy = 0, cx = 0, cy = 0;
};

/// e = ([u v] - [u_obs v_obs]) / sigma_px, [u v] the projection of the world point `p` into the
/// camera at (t, q). Parameter blocks: t (3), q (4), p (3). Fails (returns false) for a point at
/// or behind the camera, so a solver step that would put it there is rejected.
class ReprojectionResidual {
 public:
  static constexpr int kResiduals = 2;
  ReprojectionResidual(const PinholeModel& k, double u, double v, double sigma_px)
      : k_(k), u_(u), v_(v), inv_sigma_(1.0 / sigma_px) {}

  template <typename T>
  bool operator()(const T* t, const T* q, const T* p, T* residual) const {
    Eigen::Matrix<T, 3, 1> c;
    if (!to_camera(t, q, p, c)) return false;
    residual[0] = (T(k_.fx) * c.x() / c.z() + T(k_.cx) - T(u_)) * T(inv_sigma_);
    residual[1] = (T(k_.fy) * c.y() / c.z() + T(k_.cy) - T(v_)) * T(inv_sigma_);
    return true;
  }

  /// p in the camera frame: q⁻¹ (p − t); false when it is not in front of the camera.
  template <typename T>
  static bool to_camera(const T* t, const T* q, const T* p, Eigen::Matrix<T, 3, 1>& c) {
    Eigen::Map<const Eigen::Matrix<T, 3, 1>> tw(t), pw(p);
    Eigen::Map<const Eigen::Quaternion<T>> qw(q);
    c = qw.conjugate() * (pw - tw);
    return c.z() > T(1e-6);
  }

 protected:
  PinholeModel k_;
  double u_, v_, inv_sigma_;
};

/// RGB-D reprojection: the two pixel residuals plus a virtual right-camera coordinate
/// u_R = u − bf / z (as a stereo rig with baseline·fx = `bf` would see it), observed as
/// u_obs − bf / depth_obs. Depth error then weighs like disparity error: little for near points,
/// vanishing for far ones, which matches a structured-light sensor's depth noise.
class RgbdReprojectionResidual : public ReprojectionResidual {
 public:
  static constexpr int kResiduals = 3;
  RgbdReprojectionResidual(const PinholeModel& k, double u, double v, double depth_m, double bf,
                           double sigma_px)
      : ReprojectionResidual(k, u, v, sigma_px), bf_(bf), ur_(u - bf / depth_m) {}

  template <typename T>
  bool operator()(const T* t, const T* q, const T* p, T* residual) const {
    Eigen::Matrix<T, 3, 1> c;
    if (!to_camera(t, q, p, c)) return false;
    const T u = T(k_.fx) * c.x() / c.z() + T(k_.cx);
    residual[0] = (u - T(u_)) * T(inv_sigma_);
    residual[1] = (T(k_.fy) * c.y() / c.z() + T(k_.cy) - T(v_)) * T(inv_sigma_);
    residual[2] = (u - T(bf_) / c.z() - T(ur_)) * T(inv_sigma_);
    return true;
  }

 private:
  double bf_, ur_;
};

}  // namespace wisp
