#pragma once
// Each measurement's log-likelihood for one particle, from the same residual functors the
// graph and the EKF use: log p = -½ ρ(‖r‖²) of the whitened residual r, with ρ a robust loss
// (an outlier reading then lowers a particle's weight by a bounded amount instead of killing
// the filter's diversity).
#include <Eigen/Core>
#include <map>
#include <string>

#include "wisp/measurement.hpp"
#include "wisp/residuals/pose_fix2.hpp"
#include "wisp/residuals/range.hpp"
#include "wisp/residuals/rssi.hpp"
#include "wisp/residuals/whitening.hpp"

namespace wisp::pf {

enum class Loss { kNone, kHuber, kCauchy };

/// ρ(s) of a squared whitened residual s, with the loss's scale k (in sigmas).
inline double robust(double s, Loss loss, double k) {
  const double k2 = k * k;
  switch (loss) {
    case Loss::kNone: return s;
    case Loss::kHuber: return s <= k2 ? s : 2.0 * k * std::sqrt(s) - k2;
    case Loss::kCauchy: return k2 * std::log1p(s / k2);
  }
  return s;
}

/// A landmark of the known map.
struct KnownLandmark {
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
  double p0_dbm = -40, eta = 2;  ///< path loss (APs)
};

struct RadioModel {
  double d0_m = 1.0, min_distance_m = 1.0, ap_height_m = 0.0;
};

/// A PoseFix, whitened once and evaluated for each particle.
class PoseFixLikelihood {
 public:
  explicit PoseFixLikelihood(const PoseFix& f)
      : residual_(f.pose.to_pose2(), sqrt_information<3>(planar_block(f.information))) {}
  double operator()(double x, double y, double theta, Loss loss, double k) const {
    const double pose[3] = {x, y, theta};
    double r[3];
    residual_(pose, r);
    return -0.5 * robust(r[0] * r[0] + r[1] * r[1] + r[2] * r[2], loss, k);
  }

 private:
  PoseFix2Residual residual_;
};

/// One RSSI reading of a known AP.
class RssiLikelihood {
 public:
  RssiLikelihood(const Rssi& m, const KnownLandmark& ap, const RadioModel& model)
      : residual_(m.rssi_dbm, m.sigma_db, model.d0_m, model.min_distance_m, model.ap_height_m),
        ap_{ap.position.x(), ap.position.y()},
        path_loss_{ap.p0_dbm, ap.eta},
        sigma_db_(m.sigma_db),
        rssi_dbm_(m.rssi_dbm) {}
  /// `wall_loss_db`: the walls between AP and particle (multi-wall model), which lower the
  /// prediction: the residual grows by wall_loss / sigma.
  double operator()(double x, double y, Loss loss, double k, double wall_loss_db = 0.0) const {
    const double robot[2] = {x, y};
    double r;
    residual_(robot, ap_, path_loss_, &r);
    r += wall_loss_db / sigma_db_;
    return -0.5 * robust(r * r, loss, k);
  }
  /// The model's prediction of the reading at (x, y), walls included, dBm (the residual's).
  double predicted_dbm(double x, double y, double wall_loss_db = 0.0) const {
    const double robot[2] = {x, y};
    double r;
    residual_(robot, ap_, path_loss_, &r);
    return rssi_dbm_ - r * sigma_db_ - wall_loss_db;
  }
  double rssi_dbm() const { return rssi_dbm_; }
  double sigma_db() const { return sigma_db_; }

 private:
  RssiResidual<2> residual_;
  double ap_[2], path_loss_[2], sigma_db_, rssi_dbm_;
};

/// One range to a known beacon.
class RangeLikelihood {
 public:
  RangeLikelihood(const Range& m, const KnownLandmark& beacon)
      : residual_(m.range_m, m.sigma_m), beacon_{beacon.position.x(), beacon.position.y()} {}
  double operator()(double x, double y, Loss loss, double k) const {
    const double robot[2] = {x, y};
    double r;
    residual_(robot, beacon_, &r);
    return -0.5 * robust(r * r, loss, k);
  }

 private:
  RangeResidual<2> residual_;
  double beacon_[2];
};

}  // namespace wisp::pf
