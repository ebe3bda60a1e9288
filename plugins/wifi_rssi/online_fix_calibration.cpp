#include "online_fix_calibration.hpp"

#include "error_stats.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>

namespace wisp::wifi {

void OnlineFixCalibration::add(const Eigen::Vector2d& fix, const Eigen::Matrix2d& information,
                               const Eigen::Vector2d& reference) {
  const Eigen::LLT<Eigen::Matrix2d> llt(information);
  if (llt.info() != Eigen::Success) return;
  const Eigen::Vector2d w = llt.matrixU() * (fix - reference);  // Lᵀe: |w|² = eᵀ I e
  if (w.allFinite()) whitened_.push_back(w);
}

double OnlineFixCalibration::inflation() const {
  if (!ready()) return 1.0;
  std::vector<double> d2;
  d2.reserve(whitened_.size());
  for (const auto& w : whitened_) d2.push_back(w.squaredNorm());
  return std::max(1.0, upper_median(std::move(d2)) / 1.3862943611198906);
}

double OnlineFixCalibration::correlation_factor() const {
  if (!ready()) return 1.0;
  const size_t n = whitened_.size();
  double factor = 1.0;
  for (int c = 0; c < 2; ++c) {
    double mean = 0;
    for (const auto& w : whitened_) mean += w(c);
    mean /= static_cast<double>(n);
    double var = 0;
    for (const auto& w : whitened_) var += (w(c) - mean) * (w(c) - mean);
    if (!(var > 0)) continue;
    double sum = 0;
    const size_t lags = options_.max_lag ? std::min(options_.max_lag, n / 4) : n / 4;
    for (size_t k = 1; k <= lags; ++k) {
      double cov = 0;
      for (size_t i = k; i < n; ++i) cov += (whitened_[i](c) - mean) * (whitened_[i - k](c) - mean);
      const double rho = cov / var;
      if (rho <= 0) break;
      sum += rho;
    }
    factor = std::max(factor, 1.0 + 2.0 * sum);
  }
  return factor;
}

}  // namespace wisp::wifi
