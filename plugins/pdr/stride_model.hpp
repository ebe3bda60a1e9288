#pragma once
// Stride length of one detected step.
#include <algorithm>
#include <cmath>

#include "step_detector.hpp"

namespace wisp::pdr {

enum class StrideModel { kWeinberg, kFixed };

struct StrideOptions {
  StrideModel model = StrideModel::kWeinberg;
  /// Weinberg's constant K in L = K·(a_max − a_min)^¼, with a in m/s² and L in m. It depends
  /// on the walker (leg length) and on how the phone is carried.
  double weinberg_k = 0.4;
  /// Stride of the fixed model, m.
  double fixed_m = 0.7;
  /// Physical bounds of one stride, m: a reading outside is clamped.
  double min_m = 0.2, max_m = 1.4;
};

/// Length of `step`, m.
inline double stride_length(const Step& step, const StrideOptions& o) {
  const double length =
      o.model == StrideModel::kFixed
          ? o.fixed_m
          : o.weinberg_k * std::pow(std::max(0.0, step.peak_mps2 - step.valley_mps2), 0.25);
  return std::clamp(length, o.min_m, o.max_m);
}

}  // namespace wisp::pdr
