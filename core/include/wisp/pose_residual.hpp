#pragma once
// Measurement types that plugins bring (fuse's idea: sensor models bring their own constraint
// types). A PoseResidualModel is a whitened residual r(T_1, ..., T_n) ~ N(0, I) on the poses
// at n times; a sensor emits it inside a ModelMeasurement (wisp/measurement.hpp) and every
// backend uses it with no change to core: the graph as a Ceres cost on its pose nodes, the EKF
// as h(x) and H at its current pose, the particle filter as the likelihood exp(-|r|²/2).
//
// Poses reach the model as 7 numbers each, [tx ty tz qx qy qz qw] (world from body, a unit
// quaternion in Eigen's order), whatever the backend's own parameterisation: the backend
// applies the chain rule through its conversion. Write the residual as a templated functor and
// wrap it in AutoDiffPoseResidual to get the Jacobians from Ceres' automatic differentiation.
#include <cmath>
#include <memory>
#include <string>

#include <ceres/autodiff_cost_function.h>

namespace wisp {

class PoseResidualModel {
 public:
  virtual ~PoseResidualModel();  // out of line: the vtable's home is core (pose_residual.cpp)

  /// The measurement's kind, for metrics ("factors.<type>") and messages, e.g. "wall_distance".
  virtual std::string type() const = 0;
  /// m, the number of residuals.
  virtual int residual_size() const = 0;
  /// n, the number of poses (1 or 2).
  virtual int pose_count() const = 0;
  /// Fills residuals[0..m) from poses[0..n) (7 numbers each) and, when `jacobians` and
  /// jacobians[i] are not null, jacobians[i] with ∂r/∂pose_i (m × 7, row-major). Returns false
  /// when the residual cannot be evaluated there (the backend then skips it). Called from the
  /// estimator's thread, possibly many times a solve: no side effects.
  virtual bool evaluate(const double* const* poses, double* residuals,
                        double** jacobians) const = 0;
};

/// A PoseResidualModel from a functor with
///   template <class T> bool operator()(const T* pose_1[, const T* pose_2], T* residuals) const;
/// differentiated by Ceres (kPoses 1 or 2).
template <class Functor, int kResiduals, int kPoses = 1>
class AutoDiffPoseResidual final : public PoseResidualModel {
  static_assert(kPoses == 1 || kPoses == 2, "one or two poses");
  using Cost = std::conditional_t<kPoses == 1, ceres::AutoDiffCostFunction<Functor, kResiduals, 7>,
                                  ceres::AutoDiffCostFunction<Functor, kResiduals, 7, 7>>;

 public:
  AutoDiffPoseResidual(std::string type, Functor functor)
      : type_(std::move(type)),
        cost_(std::make_unique<Cost>(new Functor(std::move(functor)))) {}

  std::string type() const override { return type_; }
  int residual_size() const override { return kResiduals; }
  int pose_count() const override { return kPoses; }
  bool evaluate(const double* const* poses, double* residuals,
                double** jacobians) const override {
    return cost_->Evaluate(poses, residuals, jacobians);
  }

 private:
  std::string type_;
  std::unique_ptr<Cost> cost_;
};

/// The 7 numbers of a planar pose [x y θ] (z = 0, a rotation about z), and ∂pose/∂[x y θ]
/// (7 × 3, row-major) when `jacobian` is not null: how a planar backend (the graph's se2
/// nodes, the EKF's robot state) hands its pose to a model and carries the Jacobian back.
inline void planar_pose_numbers(const double* xyt, double* pose, double* jacobian) {
  const double s = std::sin(0.5 * xyt[2]), c = std::cos(0.5 * xyt[2]);
  const double values[7] = {xyt[0], xyt[1], 0, 0, 0, s, c};
  for (int k = 0; k < 7; ++k) pose[k] = values[k];
  if (!jacobian) return;
  for (int k = 0; k < 21; ++k) jacobian[k] = 0;
  jacobian[0 * 3 + 0] = 1;          // ∂tx/∂x
  jacobian[1 * 3 + 1] = 1;          // ∂ty/∂y
  jacobian[5 * 3 + 2] = 0.5 * c;    // ∂qz/∂θ
  jacobian[6 * 3 + 2] = -0.5 * s;   // ∂qw/∂θ
}

}  // namespace wisp
