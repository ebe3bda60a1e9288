#pragma once
// The log-distance path-loss model, P(d) = P(d0) − 10·η·log10(d/d0), and its RSSI factor.
#include <cmath>

namespace wisp {

/// Parameters of the path-loss model for one access point.
struct PathLoss {
  double p0_dbm = -40.0;  ///< P(d0): received power at the reference distance
  double eta = 2.0;       ///< path-loss exponent (free space 2, indoors 1.5–4)
  double d0_m = 1.0;      ///< reference distance
};

/// Received power at distance d, dBm. Templated for ceres::Jet.
template <typename T>
T path_loss_dbm(const T& p0_dbm, const T& eta, const T& distance_m, double d0_m) {
  using std::log10;
  return p0_dbm - T(10.0) * eta * log10(distance_m / T(d0_m));
}

/// The distance at which the model predicts `rssi_dbm` (inverse of path_loss_dbm).
inline double range_from_rssi(double rssi_dbm, const PathLoss& model) {
  return model.d0_m * std::pow(10.0, (model.p0_dbm - rssi_dbm) / (10.0 * model.eta));
}

/// Residual of one RSSI reading, (measured − predicted) / sigma, over three parameter blocks:
/// the robot (its first Dim values are the position: an SE(2) block [x y θ] with Dim 2, or an
/// SE(3) translation [x y z] with Dim 3), the AP position (Dim values) and the AP's path loss
/// [P(d0) dBm, η]. The distance is sqrt(|Δ|² + dz² + d_min²): smooth everywhere (no NaN
/// gradient at the AP) and never below d_min, where the log model breaks down.
/// `height_offset_m` (Dim 2 only) is the AP's height above the receiver.
template <int Dim>
class RssiResidual {
  static_assert(Dim == 2 || Dim == 3, "RssiResidual works in 2-D or 3-D");

 public:
  static constexpr int kResiduals = 1;
  RssiResidual(double rssi_dbm, double sigma_db, double d0_m = 1.0, double min_distance_m = 0.5,
               double height_offset_m = 0.0)
      : rssi_dbm_(rssi_dbm),
        sigma_db_(sigma_db),
        d0_m_(d0_m),
        min_distance_sq_(min_distance_m * min_distance_m),
        height_sq_(Dim == 2 ? height_offset_m * height_offset_m : 0.0) {}

  template <typename T>
  bool operator()(const T* robot, const T* ap, const T* path_loss, T* residual) const {
    using std::sqrt;
    T d2 = T(height_sq_ + min_distance_sq_);
    for (int i = 0; i < Dim; ++i) d2 += (ap[i] - robot[i]) * (ap[i] - robot[i]);
    const T predicted = path_loss_dbm(path_loss[0], path_loss[1], sqrt(d2), d0_m_);
    residual[0] = (T(rssi_dbm_) - predicted) / T(sigma_db_);
    return true;
  }

 private:
  double rssi_dbm_, sigma_db_, d0_m_, min_distance_sq_, height_sq_;
};

}  // namespace wisp
