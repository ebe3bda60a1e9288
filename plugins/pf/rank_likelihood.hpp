#pragma once
// Lim's ranked radio map (radio.likelihood: rank): a scan weighs a particle by how well the
// order of its APs by strength agrees with the order the particle's map predicts, not by the
// levels. A common offset of every reading (a phone's gain) or a shared monotone distortion
// leaves the order, and so the weight, unchanged.
//
// The model is Thurstone's: a reading of AP a is its predicted mean μ_a plus independent
// Gaussian noise of the map's predictive variance S_a (the reading's σ² plus, for a learned AP,
// its position and P(d0) uncertainty). The observed order r_(1) > r_(2) > … > r_(n) is exactly
// the intersection of the n − 1 events "neighbour k is stronger than neighbour k + 1"; its
// probability is taken as the product of theirs, Φ((μ_(k) − μ_(k+1)) / √(S_(k) + S_(k+1)))
// (the neighbours' differences share a reading, so this is the independence approximation of
// an (n − 1)-dimensional orthant probability). Nothing is fitted: the scale is the model's σ.
// A pair one of whose APs the particle has not mapped is ½, the probability of either order
// when nothing predicts it (the null), so a particle gains nothing by having mapped less.
#include <cstddef>
#include <vector>

#include "likelihood.hpp"

namespace wisp::pf {

/// The map's predictive distribution of one reading, for one particle.
struct PredictedRss {
  double mean_dbm = 0;      ///< μ: the predicted reading
  double variance_db2 = 0;  ///< S: its predictive variance (> 0 when mapped)
  bool mapped = false;      ///< false: the particle's map has no such AP (the pair is ½)
};

/// log Φ(z), accurate in the far lower tail too (its asymptotic series below z = -20, where
/// Φ itself would underflow).
double log_normal_cdf(double z);

class RankLikelihood {
 public:
  /// `observed`: the scan's readings, dBm, in the order the predictions will be given in.
  explicit RankLikelihood(const std::vector<double>& observed);
  /// The log-likelihood of the observed order under `predicted` (one per observed reading, in
  /// the same order). Each neighbour pair's −2 log p goes through the robust loss as a squared
  /// whitened residual does (−½ ρ(−2 log p); with Loss::kNone, exactly log p), so that one
  /// reading out of its place costs a bounded amount. A tie in the observed readings says
  /// nothing of their order: that pair is left out (for every particle alike).
  double operator()(const std::vector<PredictedRss>& predicted, Loss loss, double k) const;
  /// Readings of the scan.
  size_t size() const { return order_.size(); }

 private:
  std::vector<size_t> order_;  ///< indices of the readings, strongest first (ties by index)
  std::vector<char> tied_;     ///< tied_[k]: readings order_[k] and order_[k + 1] are equal
};

}  // namespace wisp::pf
