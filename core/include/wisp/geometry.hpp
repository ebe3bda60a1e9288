#pragma once
// Pose types shared by every plugin. Poses are rigid transforms body-to-world; a trajectory is
// a sequence of time-stamped poses. SE(2) quantities live in the x-y plane with yaw about z.
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cmath>

namespace wisp {

using Matrix6d = Eigen::Matrix<double, 6, 6>;
using Vector6d = Eigen::Matrix<double, 6, 1>;

/// Wraps an angle to [-pi, pi). Templated so residual functors can use it on ceres::Jet.
template <typename T>
T wrap_angle(const T& a) {
  using std::atan2;
  using std::cos;
  using std::sin;
  return atan2(sin(a), cos(a));
}

/// A planar pose: position (x, y) in metres and heading theta in radians.
struct Pose2 {
  double x = 0, y = 0, theta = 0;

  Pose2() = default;
  Pose2(double x_, double y_, double theta_) : x(x_), y(y_), theta(theta_) {}

  /// this * other: other expressed in this pose's frame, mapped to the world.
  Pose2 compose(const Pose2& o) const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {x + c * o.x - s * o.y, y + s * o.x + c * o.y, wrap_angle(theta + o.theta)};
  }
  Pose2 inverse() const {
    const double c = std::cos(theta), s = std::sin(theta);
    return {-c * x - s * y, s * x - c * y, wrap_angle(-theta)};
  }
  /// this⁻¹ * other: other seen from this pose.
  Pose2 between(const Pose2& o) const { return inverse().compose(o); }
};

/// A 3-D rigid transform: translation in metres and a unit quaternion.
struct Pose3 {
  Eigen::Vector3d t = Eigen::Vector3d::Zero();
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();

  Pose3() = default;
  Pose3(const Eigen::Vector3d& t_, const Eigen::Quaterniond& q_) : t(t_), q(q_.normalized()) {}

  static Pose3 from_pose2(const Pose2& p, double z = 0.0) {
    return {Eigen::Vector3d(p.x, p.y, z),
            Eigen::Quaterniond(Eigen::AngleAxisd(p.theta, Eigen::Vector3d::UnitZ()))};
  }
  /// Projects to the plane: x, y and the yaw of the rotation.
  Pose2 to_pose2() const {
    const Eigen::Matrix3d R = q.toRotationMatrix();
    return {t.x(), t.y(), std::atan2(R(1, 0), R(0, 0))};
  }
  Eigen::Isometry3d isometry() const {
    Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
    T.linear() = q.toRotationMatrix();
    T.translation() = t;
    return T;
  }
  static Pose3 from_isometry(const Eigen::Isometry3d& T) {
    return {T.translation(), Eigen::Quaterniond(T.rotation())};
  }
  Pose3 compose(const Pose3& o) const { return {t + q * o.t, (q * o.q).normalized()}; }
  Pose3 inverse() const {
    const Eigen::Quaterniond qi = q.conjugate();
    return {-(qi * t), qi};
  }
  Pose3 between(const Pose3& o) const { return inverse().compose(o); }
};

}  // namespace wisp
