#pragma once
// A spatially correlated Gaussian random field over the plan, for log-normal shadowing: zero
// mean, standard deviation sigma, covariance sigma² exp(-|Δ|² / (2 L²)) with L the correlation
// length. Built as a sum of random Fourier features (Rahimi & Recht): smooth, seeded, cheap
// to evaluate anywhere, no grid.
#include <random>
#include <vector>

#include <Eigen/Core>

namespace wisp::sim {

class ShadowingField {
 public:
  ShadowingField() = default;
  /// `terms` cosines; more terms make the field more Gaussian (64 is plenty).
  ShadowingField(double sigma_db, double correlation_m, int terms, std::mt19937_64& rng);
  double at(const Eigen::Vector2d& p) const;

 private:
  std::vector<Eigen::Vector2d> omega_;
  std::vector<double> phase_;
  double amplitude_ = 0;
};

}  // namespace wisp::sim
