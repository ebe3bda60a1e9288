#pragma once
// The measurement model shared by mapping and tracking: core's RssiResidual<2> with one side
// of it held constant, the robust loss both use and, given a floor plan, the losses of the
// walls between AP and receiver (multi-wall model).
#include <cmath>
#include <memory>
#include <string>

#include <ceres/ceres.h>

#include "wisp/floor_plan.hpp"
#include "wisp/residuals/rssi.hpp"

namespace wisp::wifi {

struct RssiModelOptions {
  double sigma_db = 6.0;        ///< shadowing standard deviation of one reading
  double d0_m = 1.0;            ///< reference distance of P(d0)
  double min_distance_m = 1.0;  ///< the model is not trusted closer than this
  double height_m = 0.0;        ///< AP height above the receiver
  std::string loss = "huber";   ///< none, huber or cauchy, on whitened residuals
  double loss_scale = 1.5;      ///< in sigmas
  /// Walls whose losses the prediction subtracts; none: the plain log-distance model.
  std::shared_ptr<const FloorPlan> floor_plan;

  /// Summed loss of the walls between AP and receiver, dB (0 without a floor plan).
  double wall_loss_db(const Eigen::Vector2d& ap, const Eigen::Vector2d& receiver) const {
    return floor_plan ? floor_plan->loss_db(ap, receiver) : 0.0;
  }
  /// RssiResidual's distance sqrt(|Δ|² + height² + d_min²).
  double distance_m(const Eigen::Vector2d& ap, const Eigen::Vector2d& receiver) const {
    return std::sqrt((receiver - ap).squaredNorm() + height_m * height_m +
                     min_distance_m * min_distance_m);
  }
  /// The log-distance prediction before the walls.
  double cone_dbm(double p0_dbm, double eta, const Eigen::Vector2d& ap,
                  const Eigen::Vector2d& receiver) const {
    return path_loss_dbm(p0_dbm, eta, distance_m(ap, receiver), d0_m);
  }
};

/// The value of a scalar or of a ceres::Jet (its real part).
inline double value_of(double v) { return v; }
template <typename T>
double value_of(const T& jet) {
  return jet.a;
}

/// A new robust loss per the options (nullptr for "none"); the caller owns it.
inline ceres::LossFunction* make_loss(const RssiModelOptions& o) {
  if (o.loss == "huber") return new ceres::HuberLoss(o.loss_scale);
  if (o.loss == "cauchy") return new ceres::CauchyLoss(o.loss_scale);
  return nullptr;
}

/// The walls' share of a whitened residual: their summed loss between AP and receiver over
/// sigma, counted at the values the solver holds now (piecewise constant, no gradient: the
/// solver sees each wall as a step in the cost and does not step across one that makes the
/// fit worse). Zero without a floor plan.
struct WallTerm {
  explicit WallTerm(const RssiModelOptions& o) : walls(o.floor_plan), sigma_db(o.sigma_db) {}
  template <typename T>
  void add(const T* ap, const T* receiver, T* residual) const {
    if (walls)
      residual[0] += T(walls->loss_db({value_of(ap[0]), value_of(ap[1])},
                                      {value_of(receiver[0]), value_of(receiver[1])}) /
                       sigma_db);
  }
  std::shared_ptr<const FloorPlan> walls;
  double sigma_db;
};

/// Mapping: the pose a reading was taken from is fixed; solves AP position and path loss.
struct ApSideResidual {
  ApSideResidual(const RssiModelOptions& o, double rssi_dbm, double x, double y)
      : model(rssi_dbm, o.sigma_db, o.d0_m, o.min_distance_m, o.height_m), robot{x, y}, walls(o) {}
  template <typename T>
  bool operator()(const T* ap, const T* path_loss, T* residual) const {
    const T r[2] = {T(robot[0]), T(robot[1])};
    if (!model(r, ap, path_loss, residual)) return false;
    walls.add(ap, r, residual);
    return true;
  }
  RssiResidual<2> model;
  double robot[2];
  WallTerm walls;
};

/// Tracking: the AP and its path loss are fixed; solves the receiver position.
struct PoseSideResidual {
  PoseSideResidual(const RssiModelOptions& o, double rssi_dbm, const double* ap_xy,
                   double p0_dbm, double eta)
      : model(rssi_dbm, o.sigma_db, o.d0_m, o.min_distance_m, o.height_m),
        ap{ap_xy[0], ap_xy[1]},
        path_loss{p0_dbm, eta},
        walls(o) {}
  template <typename T>
  bool operator()(const T* robot, T* residual) const {
    const T a[2] = {T(ap[0]), T(ap[1])};
    const T pl[2] = {T(path_loss[0]), T(path_loss[1])};
    if (!model(robot, a, pl, residual)) return false;
    walls.add(a, robot, residual);
    return true;
  }
  RssiResidual<2> model;
  double ap[2], path_loss[2];
  WallTerm walls;
};

}  // namespace wisp::wifi
