#pragma once
// Measurements: backend-neutral values that sensors produce and estimators consume. Every
// estimator sees the same values; the models that explain them are the residual functors in
// wisp/residuals/. Covariances are in the tangent order [tx ty tz rx ry rz] (metres, radians),
// the rotation part being a perturbation on the right: T_perturbed = T * Exp(delta).
#include <memory>
#include <string>
#include <variant>
#include <vector>

#include "wisp/geometry.hpp"
#include "wisp/pose_residual.hpp"

namespace wisp {

/// Motion between two times: T_to = T_from * delta (odometry, visual odometry).
struct RelativePose {
  double t_from = 0;
  double t_to = 0;
  Pose3 delta;
  Matrix6d covariance = Matrix6d::Identity();
};

/// An absolute pose at time t (e.g. a WiFi tracking result, a GNSS fix, a prior).
/// `information` (inverse covariance) is over [t - t_fix (world frame, metres),
/// log(R_fix⁻¹ R) (radians)]. It may be rank deficient: zero rows and columns leave that
/// component unconstrained, e.g. a WiFi fix constrains x and y only.
struct PoseFix {
  double t = 0;
  Pose3 pose;
  Matrix6d information = Matrix6d::Zero();
};

/// One received signal strength from one access point at time t.
struct Rssi {
  double t = 0;
  std::string ap_id;        ///< stable identity (BSSID, kept apart per band by the sensor)
  double rssi_dbm = 0;
  double sigma_db = 6.0;    ///< shadowing standard deviation assumed for this reading
};

/// A range from the robot at time t to landmark `landmark_id`.
struct Range {
  double t = 0;
  std::string landmark_id;
  double range_m = 0;
  double sigma_m = 0.1;
};

/// A loop: the pose at t_b seen from the pose at t_a (T_b = T_a * relative).
struct LoopClosure {
  double t_a = 0;
  double t_b = 0;
  Pose3 relative;
  Matrix6d covariance = Matrix6d::Identity();
};

/// A measurement of a type a plugin defines (wisp/pose_residual.hpp): the model's whitened
/// residual on the poses at `times` (one per pose of the model, in its order).
struct ModelMeasurement {
  std::vector<double> times;
  std::shared_ptr<const PoseResidualModel> model;
};

using Measurement = std::variant<RelativePose, PoseFix, Rssi, Range, LoopClosure, ModelMeasurement>;

/// Time of a measurement, the latest time it refers to.
inline double measurement_time(const Measurement& m) {
  struct V {
    double operator()(const RelativePose& r) const { return r.t_to; }
    double operator()(const PoseFix& r) const { return r.t; }
    double operator()(const Rssi& r) const { return r.t; }
    double operator()(const Range& r) const { return r.t; }
    double operator()(const LoopClosure& r) const { return r.t_a > r.t_b ? r.t_a : r.t_b; }
    double operator()(const ModelMeasurement& r) const {
      double latest = r.times.empty() ? 0 : r.times.front();
      for (double t : r.times) latest = t > latest ? t : latest;
      return latest;
    }
  };
  return std::visit(V{}, m);
}

/// A sensor's report of how well its own estimate is constrained at time t: the smallest
/// eigenvalue of JᵀJ of the problem it solved (near 0 means degenerate, e.g. vision lost).
struct HealthReport {
  double t = 0;
  double min_eigenvalue = 0;
};

}  // namespace wisp
