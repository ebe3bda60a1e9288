#include "gp_options.hpp"

namespace wisp::wifi {

const OptionBinding<GpOptions>& gp_binding() {
  static const auto b =
      OptionBinding<GpOptions>()
          .number("gp.bin_m", "m", 0.01, 1000,
                  "model.kind gp: an AP's mapping readings are averaged per cell of this size "
                  "before its GP is fitted (a cell's noise is sigma_n^2 over its count).",
                  [](GpOptions& o) -> double& { return o.map.bin_m; })
          .integer("gp.max_bins", "", 3, 100000,
                   "An AP with more cells is binned coarser (x1.5 until it fits): its GP costs "
                   "O(cells^3).",
                   [](GpOptions& o) -> int& { return o.map.max_bins; })
          .numbers("gp.length_m", "m", 0.01, 10000,
                   "Candidate length scales of the squared-exponential kernel; the pooled "
                   "marginal likelihood of the mapping readings picks one.",
                   [](GpOptions& o) -> std::vector<double>& { return o.map.length_m; })
          .numbers("gp.signal_sigma_db", "dB", 0.01, 100,
                   "Candidate signal sigmas (how far an AP strays from its path-loss fit).",
                   [](GpOptions& o) -> std::vector<double>& { return o.map.signal_sigma_db; })
          .numbers("gp.noise_sigma_db", "dB", 0.01, 100,
                   "Candidate reading noise sigmas.",
                   [](GpOptions& o) -> std::vector<double>& { return o.map.noise_sigma_db; })
          .integer("gp.estimation_aps", "", 1, 1000000,
                   "The hyperparameters are estimated on the APs with the most cells, at most "
                   "this many.",
                   [](GpOptions& o) -> int& { return o.map.estimation_aps; })
          .integer("gp.min_cells", "", 1, 1000000,
                   "Cells of readings an AP needs for a GP; with fewer, its path-loss fit alone "
                   "with the prior variance.",
                   [](GpOptions& o) -> int& { return o.map.min_cells; })
          .number("gp.grid_m", "m", 0, 100,
                  "Cell of the grid a scan's joint likelihood is evaluated on; 0: a quarter of "
                  "the estimated length scale (metric gp.grid_m).",
                  [](GpOptions& o) -> double& { return o.locator.grid_m; })
          .number("gp.domain_margin_m", "m", 0, 10000,
                  "The grid covers the box of every mapping reading grown by this, within "
                  "model.floor_plan's box when there is one: no fix lies beyond it.",
                  [](GpOptions& o) -> double& { return o.locator.domain_margin_m; })
          .number("gp.walked_radius_m", "m", 0, 10000,
                  "Cells farther than this from every mapping reading's position carry no "
                  "posterior weight: a fix stays where the survey walked. 0: the whole mapped "
                  "area.",
                  [](GpOptions& o) -> double& { return o.locator.walked_radius_m; })
          .integer("gp.region_aps", "", 1, 1000000,
                   "A scan is located within the readings' boxes (grown by 3 length scales) "
                   "of its strongest this many mapped APs.",
                   [](GpOptions& o) -> int& { return o.locator.region_aps; })
          .number("gp.temperature", "", 0.01, 1e6,
                  "The scan's summed log-likelihood is divided by this (its readings are not "
                  "independent); with tracking.calibrate it is estimated instead.",
                  [](GpOptions& o) -> double& { return o.locator.temperature; })
          .numbers("gp.calibration_temperatures", "", 0.01, 1e6,
                   "tracking.calibrate: the candidates; the smallest at which 95 % of the "
                   "cross-validated errors lie inside their 95 % ellipses.",
                   [](GpOptions& o) -> std::vector<double>& { return o.temperatures; })
          .integer("gp.calibration_folds", "", 2, 1000,
                   "tracking.calibrate: folds of the mapping walks (walk k in fold k mod K); each "
                   "is located on the GP map of the others, so the held-out errors are those of "
                   "a map of (K-1)/K of the survey.",
                   [](GpOptions& o) -> int& { return o.calibration_folds; })
          .numbers("gp.calibration_thresholds_dbm", "dBm", -1000, 0,
                   "tracking.calibrate: candidate thresholds beta for the GP (each at or above "
                   "rssi_threshold_dbm); the one whose cross-validated fixes have the smallest "
                   "RMSE maps and tracks (metric gp.threshold_dbm). Empty: rssi_threshold_dbm.",
                   [](GpOptions& o) -> std::vector<double>& { return o.thresholds_dbm; })
          .number("gp.mode_distance_m", "m", 0, 10000,
                  "Posterior weight this far from the best cell counts toward a multi-modal "
                  "scan (metric tracking.multimodal_scans).",
                  [](GpOptions& o) -> double& { return o.locator.mode_distance_m; })
          .number("gp.mode_mass", "", 0, 1,
                  "...when it is at least this fraction of the posterior.",
                  [](GpOptions& o) -> double& { return o.locator.mode_mass; });
  return b;
}

}  // namespace wisp::wifi
