#pragma once
// Composition of consecutive relative motions (50 Hz odometry, visual odometry) into one
// node-to-node motion, with its covariance propagated to first order.
#include "wisp/geometry.hpp"
#include "wisp/measurement.hpp"

namespace wisp {

/// Adjoint of T in the tangent order [translation; rotation] of measurement.hpp:
/// T · Exp(ξ) · T⁻¹ = Exp(Ad_T · ξ), Ad_T = [R, [t]× R; 0, R].
Matrix6d se3_adjoint(const Pose3& T);

/// The motion since a base pose node. Composing D ∘ d with right perturbations gives
/// Σ' = Ad(d⁻¹) Σ Ad(d⁻¹)ᵀ + Σ_d. The same formula serves SE(2): for planar motion the
/// [x y yaw] block of Σ' depends only on the [x y yaw] blocks of Σ and Σ_d (it is the SE(2)
/// adjoint), so planar odometry is not approximated by a plain sum of covariances.
class MotionAccumulator {
 public:
  /// Starts an empty motion at the base node's time.
  void restart(double t_base);
  /// Appends a motion that starts where the accumulated one ends.
  void add(const RelativePose& motion);

  bool empty() const { return count_ == 0; }
  int count() const { return count_; }
  double t_base() const { return t_base_; }
  /// Time the motion reaches (t_base() while empty).
  double t_end() const { return t_end_; }
  const Pose3& delta() const { return delta_; }
  const Matrix6d& covariance() const { return covariance_; }
  /// Rotation angle of delta(), radians.
  double rotation_angle() const;

 private:
  double t_base_ = 0, t_end_ = 0;
  int count_ = 0;
  Pose3 delta_;
  Matrix6d covariance_ = Matrix6d::Zero();
};

}  // namespace wisp
