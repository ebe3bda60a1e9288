#pragma once
// The upper median the calibrations and the timing metric share (position errors are
// summarised by core's evaluators/position_errors.hpp).
#include <algorithm>
#include <vector>

namespace wisp::wifi {

/// The upper median of `v` (its element n/2 once sorted); 0 for none.
inline double upper_median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  const auto mid = v.begin() + static_cast<std::ptrdiff_t>(v.size() / 2);
  std::nth_element(v.begin(), mid, v.end());
  return *mid;
}

}  // namespace wisp::wifi
