#pragma once
// Every key of the ranging sensor, declared once (wisp/option_binding.hpp).
#include "wisp/config.hpp"

namespace wisp::ranging {

struct RangingOptions {
  double sigma_m = 0.1;  ///< of one range
  /// Readings outside [min_range_m, max_range_m] are dropped.
  double min_range_m = 0;
  double max_range_m = 1e9;
};

Schema ranging_schema();
/// Reads a validated config section.
RangingOptions read_ranging_options(const Config& config);

}  // namespace wisp::ranging
