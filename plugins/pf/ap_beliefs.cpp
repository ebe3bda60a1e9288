#include "ap_beliefs.hpp"

#include <cmath>

#include "wisp/residuals/rssi.hpp"

namespace wisp::pf {

double update_belief(const ApBelief& b, double x, double y, double rssi_dbm, double sigma_db,
                     const ApSlamOptions& o, ApBelief& updated, double* predicted_dbm,
                     double* predicted_var_db2) {
  // h = P(d0) - 10 η log10(d / d0), d = sqrt(|ap - x|² + h_ap² + d_min²): RssiResidual's model.
  auto predict = [&](const Eigen::Vector3d& m, Eigen::RowVector3d& H) {
    const Eigen::Vector2d d_xy(m.x() - x, m.y() - y);
    const double d2 = d_xy.squaredNorm() + o.ap_height_m * o.ap_height_m +
                      o.min_distance_m * o.min_distance_m;
    const double k = -10.0 * o.eta / (std::log(10.0) * d2);
    H = Eigen::RowVector3d(k * d_xy.x(), k * d_xy.y(), 1.0);
    return path_loss_dbm(m.z(), o.eta, std::sqrt(d2), o.d0_m);
  };
  const double r2 = sigma_db * sigma_db;
  Eigen::RowVector3d H;
  const double predicted = predict(b.mean, H);
  const double S = (H * b.covariance * H.transpose())(0, 0) + r2;
  if (predicted_dbm) *predicted_dbm = predicted;
  if (predicted_var_db2) *predicted_var_db2 = S;
  const double nu = rssi_dbm - predicted;
  const double m2 = nu * nu / S, gate2 = o.gate_sigma * o.gate_sigma;
  updated = b;
  // Beyond the gate the reading is an outlier for this map: a bounded penalty, no update.
  if (m2 > gate2) return -0.5 * gate2 - 0.5 * std::log(S / r2);
  const double loglik = -0.5 * m2 - 0.5 * std::log(S / r2);
  // Iterated EKF: relinearise at the updated mean (Gauss-Newton on prior + reading), since
  // the log of the distance bends a lot within the spread of a new AP.
  Eigen::Vector3d m = b.mean;
  Eigen::Vector3d K = Eigen::Vector3d::Zero();
  Eigen::RowVector3d Hi = H;
  for (int it = 0; it < 3; ++it) {
    const double h = it == 0 ? predicted : predict(m, Hi);  // the first at the prior's mean
    const double Si = (Hi * b.covariance * Hi.transpose())(0, 0) + r2;
    K = b.covariance * Hi.transpose() / Si;
    m = b.mean + K * (rssi_dbm - h - (Hi * (b.mean - m))(0, 0));
  }
  updated.mean = m;
  updated.covariance = (Eigen::Matrix3d::Identity() - K * Hi) * b.covariance;
  updated.covariance = 0.5 * (updated.covariance + updated.covariance.transpose());
  ++updated.readings;
  return loglik;
}

}  // namespace wisp::pf
