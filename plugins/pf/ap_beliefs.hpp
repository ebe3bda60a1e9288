#pragma once
// Survey-free WiFi SLAM's radio side, Rao-Blackwellised: each particle keeps its own estimate
// of every AP it has heard (position and P(d0), a Gaussian updated by an EKF on each reading
// through RssiResidual's model), given that particle's path. A particle is weighed by the
// predictive likelihood of each reading under its own map, as Lim's particles are weighed by
// how well their radio maps explain the scan. Beliefs are immutable and shared: resampling
// copies pointers, an update makes a new belief.
#include <Eigen/Core>
#include <memory>
#include <vector>

namespace wisp::pf {

struct ApBelief {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  ///< x, y, P(d0) dBm
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Identity();
  int readings = 0;
};

using ParticleMap = std::vector<std::shared_ptr<const ApBelief>>;  ///< by learned AP index

struct ApSlamOptions {
  double p0_prior_dbm = -40;     ///< prior mean of an AP's P(d0)
  double p0_prior_sigma_db = 8;  ///< its spread
  double eta = 2.0;              ///< path-loss exponent of every AP (global)
  double d0_m = 1.0, min_distance_m = 1.0, ap_height_m = 0.0;
  double init_sigma_m = 3.0;     ///< spread of a learned AP's position when it starts
  double gate_sigma = 5.0;       ///< a reading this many predicted sigmas off updates nothing
};

/// The predictive log-likelihood of a reading under `belief` (normalised to the reading's own
/// sigma, so particles compare), and the updated belief in `updated` (unchanged when gated).
/// `predicted_dbm` and `predicted_var_db2`, when given, receive the predictive mean and
/// variance of the reading (before the update), for a likelihood of the scan's order.
double update_belief(const ApBelief& belief, double x, double y, double rssi_dbm,
                     double sigma_db, const ApSlamOptions& o, ApBelief& updated,
                     double* predicted_dbm = nullptr, double* predicted_var_db2 = nullptr);

}  // namespace wisp::pf
