#include "rank_likelihood.hpp"

#include <algorithm>
#include <cmath>
#include <numeric>

namespace wisp::pf {

double log_normal_cdf(double z) {
  if (z > -20.0) return std::log(0.5 * std::erfc(-z / std::sqrt(2.0)));
  // Φ(z) = φ(z) / |z| · (1 − 1/z² + 3/z⁴ − …) for z → −∞.
  const double z2 = z * z;
  return -0.5 * z2 - 0.5 * std::log(2.0 * M_PI) - std::log(-z) + std::log1p(-1.0 / z2 + 3.0 / (z2 * z2));
}

RankLikelihood::RankLikelihood(const std::vector<double>& observed) : order_(observed.size()) {
  std::iota(order_.begin(), order_.end(), size_t(0));
  // Ties broken by index, so that every particle walks the same order.
  std::stable_sort(order_.begin(), order_.end(),
                   [&](size_t a, size_t b) { return observed[a] > observed[b]; });
  tied_.assign(order_.size(), 0);
  for (size_t k = 0; k + 1 < order_.size(); ++k)
    tied_[k] = observed[order_[k]] == observed[order_[k + 1]];
}

double RankLikelihood::operator()(const std::vector<PredictedRss>& predicted, Loss loss,
                                  double k) const {
  // Either order of a pair nothing predicts: p = ½, as a squared residual −2 log ½.
  const double null_s = 2.0 * std::log(2.0);
  double sum = 0;
  for (size_t n = 0; n + 1 < order_.size(); ++n) {
    if (tied_[n]) continue;
    const PredictedRss& a = predicted[order_[n]];  // observed the stronger
    const PredictedRss& b = predicted[order_[n + 1]];
    double s = null_s;
    if (a.mapped && b.mapped) {
      const double z = (a.mean_dbm - b.mean_dbm) / std::sqrt(a.variance_db2 + b.variance_db2);
      s = -2.0 * log_normal_cdf(z);
    }
    sum += -0.5 * robust(s, loss, k);
  }
  return sum;
}

}  // namespace wisp::pf
