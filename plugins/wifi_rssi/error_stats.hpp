#pragma once
// Summary statistics of position errors, the columns of the paper's tables.
#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "wisp/plugin.hpp"

namespace wisp::wifi {

/// The upper median of `v` (its element n/2 once sorted); 0 for none.
inline double upper_median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

/// Writes <prefix>_rmse_m, _mean_m, _median_m, _std_m, _min_m, _max_m and _count of `errors`
/// (metres) into `m`; only the count when there are none.
inline void put_error_stats(const std::string& prefix, std::vector<double> errors, Metrics& m) {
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

}  // namespace wisp::wifi
