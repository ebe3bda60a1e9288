#include "graph/motion_accumulator.hpp"

namespace wisp {
namespace {

Eigen::Matrix3d skew(const Eigen::Vector3d& v) {
  Eigen::Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

}  // namespace

Matrix6d se3_adjoint(const Pose3& T) {
  const Eigen::Matrix3d R = T.q.toRotationMatrix();
  Matrix6d ad = Matrix6d::Zero();
  ad.topLeftCorner<3, 3>() = R;
  ad.topRightCorner<3, 3>() = skew(T.t) * R;
  ad.bottomRightCorner<3, 3>() = R;
  return ad;
}

void MotionAccumulator::restart(double t_base) {
  t_base_ = t_end_ = t_base;
  count_ = 0;
  delta_ = Pose3();
  covariance_.setZero();
}

void MotionAccumulator::add(const RelativePose& m) {
  const Matrix6d ad = se3_adjoint(m.delta.inverse());
  const Matrix6d sym = 0.5 * (m.covariance + m.covariance.transpose());
  covariance_ = ad * covariance_ * ad.transpose() + sym;
  covariance_ = 0.5 * (covariance_ + covariance_.transpose());  // keep it exactly symmetric
  delta_ = delta_.compose(m.delta);
  t_end_ = m.t_to;
  ++count_;
}

double MotionAccumulator::rotation_angle() const { return Eigen::AngleAxisd(delta_.q).angle(); }

}  // namespace wisp
