#pragma once
// The measurement model shared by mapping and tracking: core's RssiResidual<2> with one side
// of it held constant, and the robust loss both use.
#include <memory>
#include <string>

#include <ceres/ceres.h>

#include "wisp/residuals/rssi.hpp"

namespace wisp::wifi {

struct RssiModelOptions {
  double sigma_db = 6.0;        ///< shadowing standard deviation of one reading
  double d0_m = 1.0;            ///< reference distance of P(d0)
  double min_distance_m = 1.0;  ///< the model is not trusted closer than this
  double height_m = 0.0;        ///< AP height above the receiver
  std::string loss = "huber";   ///< none, huber or cauchy, on whitened residuals
  double loss_scale = 1.5;      ///< in sigmas
};

/// A new robust loss per the options (nullptr for "none"); the caller owns it.
inline ceres::LossFunction* make_loss(const RssiModelOptions& o) {
  if (o.loss == "huber") return new ceres::HuberLoss(o.loss_scale);
  if (o.loss == "cauchy") return new ceres::CauchyLoss(o.loss_scale);
  return nullptr;
}

/// Mapping: the pose a reading was taken from is fixed; solves AP position and path loss.
struct ApSideResidual {
  ApSideResidual(const RssiModelOptions& o, double rssi_dbm, double x, double y)
      : model(rssi_dbm, o.sigma_db, o.d0_m, o.min_distance_m, o.height_m), robot{x, y} {}
  template <typename T>
  bool operator()(const T* ap, const T* path_loss, T* residual) const {
    const T r[2] = {T(robot[0]), T(robot[1])};
    return model(r, ap, path_loss, residual);
  }
  RssiResidual<2> model;
  double robot[2];
};

/// Tracking: the AP and its path loss are fixed; solves the receiver position.
struct PoseSideResidual {
  PoseSideResidual(const RssiModelOptions& o, double rssi_dbm, const double* ap_xy,
                   double p0_dbm, double eta)
      : model(rssi_dbm, o.sigma_db, o.d0_m, o.min_distance_m, o.height_m),
        ap{ap_xy[0], ap_xy[1]},
        path_loss{p0_dbm, eta} {}
  template <typename T>
  bool operator()(const T* robot, T* residual) const {
    const T a[2] = {T(ap[0]), T(ap[1])};
    const T pl[2] = {T(path_loss[0]), T(path_loss[1])};
    return model(robot, a, pl, residual);
  }
  RssiResidual<2> model;
  double ap[2], path_loss[2];
};

}  // namespace wisp::wifi
