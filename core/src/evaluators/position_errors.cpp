#include "wisp/evaluators/position_errors.hpp"

#include <algorithm>
#include <cmath>

namespace wisp {

std::vector<double> position_errors(const PlanarTruth& truth, const TruthFrame& frame,
                                    const std::vector<StampedPosition2>& positions) {
  std::vector<double> e;
  for (const StampedPosition2& raw : positions) {
    const Eigen::Vector2d p = frame.apply(raw.p);
    if (const auto at = truth.position_at(raw.t)) e.push_back((*at - p).norm());
  }
  return e;
}

void put_position_error_stats(const std::string& prefix, std::vector<double> errors, Metrics& m) {
  m[prefix + "_count"] = static_cast<double>(errors.size());
  if (errors.empty()) return;
  std::sort(errors.begin(), errors.end());
  double sum = 0, sq = 0;
  for (double e : errors) {
    sum += e;
    sq += e * e;
  }
  const double n = static_cast<double>(errors.size());
  const double mean = sum / n;
  const size_t h = errors.size() / 2;
  m[prefix + "_rmse_m"] = std::sqrt(sq / n);
  m[prefix + "_mean_m"] = mean;
  m[prefix + "_median_m"] = errors.size() % 2 ? errors[h] : 0.5 * (errors[h - 1] + errors[h]);
  m[prefix + "_std_m"] = std::sqrt(std::max(0.0, sq / n - mean * mean));
  m[prefix + "_min_m"] = errors.front();
  m[prefix + "_max_m"] = errors.back();
}

}  // namespace wisp
