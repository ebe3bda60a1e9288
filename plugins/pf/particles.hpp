#pragma once
// A weighted set of planar poses: normalisation in log space, effective sample size,
// low-variance resampling and the weighted summary (mean, covariance, radius of a mass).
#include <Eigen/Core>
#include <vector>

namespace wisp::pf {

struct ParticleSet {
  std::vector<double> x, y, theta;
  std::vector<double> log_w;  ///< log weights, not normalised; -inf: a dead particle

  size_t size() const { return x.size(); }
  void resize(size_t n) {
    x.resize(n);
    y.resize(n);
    theta.resize(n);
    log_w.resize(n);
  }
  /// Weights normalised to sum 1 (all zero when every particle is dead).
  std::vector<double> weights() const;
  /// Sets every log weight to log(w) of the normalised weights (keeps them comparable).
  void normalise();
  bool all_dead() const;
};

/// 1 / Σ w², of normalised weights.
double effective_sample_size(const std::vector<double>& weights);

/// Indices of the particles drawn by low-variance (systematic) resampling: one uniform offset
/// `u` in [0, 1) spaces N pointers 1/N apart over the cumulative weights.
std::vector<size_t> low_variance_indices(const std::vector<double>& weights, double u);

struct PoseSummary {
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();  ///< x, y, circular mean of theta
  Eigen::Matrix3d covariance = Eigen::Matrix3d::Zero();
  /// Smallest radius about the mean position that holds `mass` of the weight, m.
  double radius = 0;
};

PoseSummary summarise(const ParticleSet& particles, const std::vector<double>& weights,
                      double mass);
/// Only the mean of summarise(): x, y and the circular mean of theta.
Eigen::Vector3d weighted_mean(const ParticleSet& particles, const std::vector<double>& weights);

}  // namespace wisp::pf
