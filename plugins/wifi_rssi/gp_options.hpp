#pragma once
// The GP radio map's keys (`gp.*`), declared once through core's OptionBinding.
#include "gp_locator.hpp"
#include "gp_radio_map.hpp"
#include "wisp/option_binding.hpp"

namespace wisp::wifi {

struct GpOptions {
  GpRadioMapOptions map;
  GpLocatorOptions locator;
  /// Candidate temperatures for tracking.calibrate (the smallest at which 95 % of the
  /// cross-validated errors lie inside their 95 % ellipses is chosen).
  std::vector<double> temperatures = {0.5, 0.75, 1, 1.5, 2, 3, 4, 6, 8, 12, 16, 24, 32, 48, 64};
  /// Folds of the GP's cross-validation (walk k in fold k mod K).
  int calibration_folds = 8;
  /// Candidate thresholds β for tracking.calibrate to choose from (none: rssi_threshold_dbm).
  std::vector<double> thresholds_dbm;
};

const OptionBinding<GpOptions>& gp_binding();

}  // namespace wisp::wifi
