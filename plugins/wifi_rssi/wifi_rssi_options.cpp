#include "wifi_rssi_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::wifi {
namespace {

using O = WifiRssiOptions;
using Strings = std::vector<std::string>;

// Long by design: the options' table, one binding a key; split, the table would scatter.
const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .choice("pose_source", {"groundtruth", "estimator"},
              "Poses for mapping: `groundtruth` (the survey stream, scans at its poses are "
              "mapped, the others tracked) or `estimator` (estimator pose_at(t); every scan is "
              "tracked, then mapped).",
              [](O& o) -> std::string& { return o.pose_source; })
      .text("survey_stream",
            "Stream of GroundTruthSample poses of the mapping walks (pose_source: groundtruth).",
            [](O& o) -> std::string& { return o.survey_stream; })
      .text("truth_stream",
            "Stream of held-out ground truth, used ONLY to score errors into metrics, never to "
            "estimate.",
            [](O& o) -> std::string& { return o.truth_stream; })
      .number("survey_max_dt_s", "s", 0, 1e6,
              "A scan within this of the latest survey pose is a mapping scan.",
              [](O& o) -> double& { return o.survey_max_dt_s; })
      .number("survey_noise.drift_m_per_sqrt_m", "m/sqrt(m)", 0, 100,
              "Random-walk drift added to survey poses per axis, per sqrt metre travelled "
              "(emulates visual odometry); seeded by the run seed.",
              [](O& o) -> double& { return o.survey_drift_m_per_sqrt_m; })
      .number("survey_noise.sigma_m", "m", 0, 100,
              "White noise added to each survey pose per axis.",
              [](O& o) -> double& { return o.survey_sigma_m; })
      .number("survey_noise.reset_gap_s", "s", 0, 1e9,
              "A gap this long between survey poses starts a new walk: the drift restarts at 0.",
              [](O& o) -> double& { return o.survey_reset_gap_s; })
      .number("rssi_threshold_dbm", "dBm", -1000, 0,
              "β: readings below are not used for mapping or tracking. -120 (or lower) = none.",
              [](O& o) -> double& { return o.rssi_threshold_dbm; })
      .integer("min_observations", "", 1, 1e9, "α: readings (>= β) before an AP is mapped.",
               [](O& o) -> int& { return o.mapping.min_observations; })
      .choice("init", {"mean", "rssi_weighted_mean"},
              "Initial AP position: `mean` of the poses it was heard from, or "
              "`rssi_weighted_mean`.",
              [](O& o) -> std::string& { return o.init; })
      .flag("key_by_band", "AP identity is BSSID@band (2.4/5/6 GHz) instead of the BSSID alone.",
            [](O& o) -> bool& { return o.key_by_band; })
      .strings("allow_ssids", "Only these SSIDs (empty: all).",
               [](O& o) -> Strings& { return o.allow_ssids; })
      .strings("deny_ssids", "These SSIDs are ignored.",
               [](O& o) -> Strings& { return o.deny_ssids; })
      .strings("allow_bssids", "Only these BSSIDs, lower-case (empty: all).",
               [](O& o) -> Strings& { return o.allow_bssids; })
      .strings("deny_bssids", "These BSSIDs are ignored.",
               [](O& o) -> Strings& { return o.deny_bssids; })
      .number("max_age_s", "s", 0, 1e12,
              "Readings last seen longer ago than this before the scan are dropped (cached).",
              [](O& o) -> double& { return o.max_age_s; })
      .flag("strict",
            "Data anomalies (duplicate BSSID, RSSI outside [-120, 0] dBm, time going backwards) "
            "are errors (exit 3) instead of counted warnings.",
            [](O& o) -> bool& { return o.strict; })
      .choice("model.kind", {"log_distance", "gp"},
              "Radio map tracking locates scans on: `log_distance` (each AP's path-loss fit, LM "
              "from a few starts, information J^T J) or `gp` (the fit plus a Gaussian process "
              "over its readings' residuals, gp.*; a scan scored as one joint likelihood on a "
              "grid over the mapped area, the fix its posterior mean and covariance). gp needs "
              "pose_source groundtruth (or load_map).",
              [](O& o) -> std::string& { return o.model_kind; })
      .part(gp_binding(), [](O& o) -> GpOptions& { return o.gp; })
      .number("model.sigma_db", "dB", 0.01, 100, "Shadowing sigma of one reading.",
              [](O& o) -> double& { return o.model.sigma_db; })
      .number("model.d0_m", "m", 1e-3, 1e3, "Reference distance of P(d0).",
              [](O& o) -> double& { return o.model.d0_m; })
      .number("model.min_distance_m", "m", 1e-3, 1e3,
              "The model's distance never goes below this (no singularity at the AP).",
              [](O& o) -> double& { return o.model.min_distance_m; })
      .number("model.ap_height_m", "m", 0, 1e3, "AP height above the receiver.",
              [](O& o) -> double& { return o.model.height_m; })
      .choice("model.loss", {"none", "huber", "cauchy"}, "Robust loss on whitened residuals.",
              [](O& o) -> std::string& { return o.model.loss; })
      .number("model.loss_scale", "sigma", 1e-3, 1e3, "Scale of the robust loss.",
              [](O& o) -> double& { return o.model.loss_scale; })
      .optional_path("model.floor_plan",
                     "YAML file with a walls: list (points, closed, loss_db; a simulator world "
                     "file is one): mapping and tracking subtract the losses of the walls "
                     "between AP and receiver (multi-wall model). The raw Rssi sent to a tight "
                     "estimator do not.",
                     [](O& o) -> std::optional<std::string>& { return o.floor_plan_file; })
      .optional_path("gp.walkable_area",
                     "Floor plan whose walkable area holds a GP fix (ILC's geojson_map.json: its "
                     "outline less its shops; a YAML wall plan is everywhere): grid cells with no "
                     "walkable point carry no posterior weight.",
                     [](O& o) -> std::optional<std::string>& { return o.walkable_area_file; })
      .number("model.wall_loss_db", "dB", 0, 100,
              "Loss of one crossing of a floor-plan wall that gives none of its own (with "
              "model.estimate_wall_loss, the start of the estimate and the value kept when the "
              "readings cannot give one).",
              [](O& o) -> double& { return o.wall_loss_db; })
      .flag("model.estimate_wall_loss",
            "With a floor plan, estimate that loss from the mapping readings each time a "
            "mapping walk ends: the within-AP slope of the fits' residuals on the wall "
            "crossings (Huber-weighted), re-mapped and estimated again, twice (metrics "
            "model.wall_loss_db, model.wall_loss_se_db).",
            [](O& o) -> bool& { return o.estimate_wall_loss; })
      .number("mapping.p0_prior_dbm", "dBm", -200, 50, "Prior mean of P(d0).",
              [](O& o) -> double& { return o.mapping.p0_prior_dbm; })
      .number("mapping.p0_prior_sigma_db", "dB", 1e-3, 1e3, "Prior sigma of P(d0).",
              [](O& o) -> double& { return o.mapping.p0_prior_sigma_db; })
      .number("mapping.eta_prior", "", 0.5, 6, "Global η each AP is pulled to.",
              [](O& o) -> double& { return o.mapping.eta_prior; })
      .number("mapping.eta_prior_sigma", "", 1e-3, 1e3, "Sigma of the η prior.",
              [](O& o) -> double& { return o.mapping.eta_prior_sigma; })
      .number("mapping.position_prior_sigma_m", "m", 1e-3, 1e6,
              "Pull of an AP toward its initial mean (keeps APs heard along a line finite).",
              [](O& o) -> double& { return o.mapping.position_prior_sigma_m; })
      .integer("mapping.max_iterations", "", 1, 1000, "LM iterations per AP solve.",
               [](O& o) -> int& { return o.mapping.max_iterations; })
      .number("mapping.resolve_growth", "", 0, 1e6,
              "A mapped AP is re-solved when its readings grew by this fraction since its last "
              "solve (0: on every new reading); all are brought up to date at the end.",
              [](O& o) -> double& { return o.mapping.resolve_growth; })
      .flag("mapping.at_last_seen",
            "A reading is mapped at the survey pose of the time its AP was last seen (the scan "
            "time less the reading's age, interpolated between the walk's survey poses), not "
            "at the scan's: a phone reports cached readings taken metres back. A cached copy "
            "of a reading already mapped (same AP, same last-seen time) is not mapped again.",
            [](O& o) -> bool& { return o.map_at_last_seen; })
      .flag("mapping.follow_estimator",
            "With pose_source estimator: each reading stays tied to the time it was taken (its "
            "scan's, or its last-seen time with mapping.at_last_seen) and is moved to where the "
            "estimator now puts that time before every re-solve (every mapping.update_every "
            "scans), so a stretch the estimator later corrects (a loop closure) no longer "
            "carries its old error into the map and every fix made on it. When any reading "
            "moved, every AP with new readings is re-solved (mapping.resolve_growth does not "
            "hold it back), and each re-anchoring asks the estimator for every mapped reading's "
            "pose: its cost grows with the run.",
            [](O& o) -> bool& { return o.map_follow_estimator; })
      .number("tracking.max_age_s", "s", 0, 1e12,
              "Readings older than this at the scan are left out of its tracking (the walker "
              "has moved on since); mapping and fingerprints keep them.",
              [](O& o) -> double& { return o.tracking_max_age_s; })
      .integer("mapping.update_every", "scans", 1, 1e9,
               "Re-solve the APs with new readings every this many mapping scans (and at the "
               "end).",
               [](O& o) -> int& { return o.update_every; })
      .integer("tracking.min_aps", "", 3, 1e6,
               "Fewer mapped APs in a scan: no fix (a health report of 0 instead).",
               [](O& o) -> int& { return o.tracking.min_aps; })
      .integer("tracking.max_iterations", "", 1, 1000, "LM iterations per scan.",
               [](O& o) -> int& { return o.tracking.max_iterations; })
      .integer("tracking.init_strongest", "", 1, 1e6,
               "Initial guess: power-weighted centroid of this many strongest mapped APs.",
               [](O& o) -> int& { return o.tracking.init_strongest; })
      .number("tracking.previous_max_age_s", "s", 0, 1e9,
              "The previous fix is also tried as a start when at most this old.",
              [](O& o) -> double& { return o.tracking.previous_max_age_s; })
      .flag("tracking.wknn_start", "Hybrid: also start LM from the WKNN fingerprint estimate.",
            [](O& o) -> bool& { return o.wknn_start; })
      .number("tracking.min_eigenvalue", "1/m^2", 0, 1e12,
              "A fix whose smallest eigenvalue of JᵀJ is below this is degenerate: not emitted.",
              [](O& o) -> double& { return o.min_eigenvalue; })
      .number("tracking.information_scale", "", 0, 1e12,
              "Scales the PoseFix information handed to the estimator.",
              [](O& o) -> double& { return o.information_scale; })
      .choice("tracking.fix", {"model", "wknn", "both"},
              "What each tracked scan hands the estimator as a PoseFix: the `model` fix (LM on "
              "the AP map, information JᵀJ), the `wknn` fingerprint estimate (covariance: the "
              "weighted spread of its neighbours' positions plus tracking.wknn_sigma_floor_m), "
              "or `both`.",
              [](O& o) -> std::string& { return o.fix; })
      .flag("tracking.calibrate",
            "Estimate from the survey how far the fixes' covariances can be trusted (two-fold "
            "cross-validation over the mapping walks: each fold located against the other's AP "
            "map and fingerprints) and inflate the model's and the WKNN fix's covariance by the "
            "median squared Mahalanobis distance over its value for a right covariance "
            "(metrics tracking.covariance_inflation.*); pose_source groundtruth only.",
            [](O& o) -> bool& { return o.calibrate; })
      .flag("tracking.self_calibrate",
            "pose_source estimator: weigh each model fix by how its predecessors agreed with "
            "the estimator's own pose at their times (held by another sensor): information J^T "
            "J over the median squared Mahalanobis innovation / 2 ln 2 and over the "
            "innovations' integrated autocorrelation (consecutive fixes share one online map's "
            "errors). No fix is emitted before tracking.self_calibrate_min_fixes innovations.",
            [](O& o) -> bool& { return o.self_calibrate; })
      .integer("tracking.self_calibrate_min_fixes", "", 2, 1e9,
               "Innovations before tracking.self_calibrate trusts its estimate.",
               [](O& o) -> int& { return o.self_calibrate_min_fixes; })
      .number("tracking.wknn_sigma_floor_m", "m", 0, 1e6,
              "Added in quadrature to the WKNN fix's spread: its neighbours may all sit in one "
              "spot, the walker never exactly there.",
              [](O& o) -> double& { return o.wknn_sigma_floor_m; })
      .flag("emit_rssi",
            "Also emit each tracked scan's raw Rssi measurements (tightly coupled estimators).",
            [](O& o) -> bool& { return o.emit_rssi; })
      .flag("rssi_every_scan",
            "With emit_rssi: the raw Rssi of every tracked scan, also of one without a fix (for "
            "an estimator with its own map, e.g. the particle filter on a known map).",
            [](O& o) -> bool& { return o.rssi_every_scan; })
      .flag("fingerprint.enabled", "Record the radio map and score NN / WKNN on the tracked scans.",
            [](O& o) -> bool& { return o.fingerprints; })
      .number("fingerprint.rssi_threshold_dbm", "dBm", -1000, 0,
              "Readings below are left out of fingerprints.",
              [](O& o) -> double& { return o.fingerprint_rssi_threshold_dbm; })
      .number("fingerprint.max_age_s", "s", 0, 1e12,
              "Readings older than this at the scan are left out of fingerprints and their "
              "queries (NN / WKNN compare scans as the phone reported them at one time).",
              [](O& o) -> double& { return o.fingerprint_max_age_s; })
      .integer("fingerprint.strongest", "", 1, 1e6,
               "APs of each scan compared: the strongest ones.",
               [](O& o) -> int& { return o.fingerprint.strongest; })
      .integer("fingerprint.k", "", 1, 1e6, "Neighbours of WKNN.",
               [](O& o) -> int& { return o.fingerprint.k; })
      .choice("fingerprint.weights", {"uniform", "inverse_distance", "inverse_square"},
              "WKNN weights.", [](O& o) -> std::string& { return o.fingerprint.weights; })
      .number("fingerprint.missing_dbm", "dBm", -1000, 0,
              "Value of an AP that one scan has and the other not.",
              [](O& o) -> double& { return o.fingerprint.missing_dbm; })
      .optional_path("save_map",
                     "Folder to write aps.csv and radiomap.csv to at the end of the run.",
                     [](O& o) -> std::optional<std::string>& { return o.save_map; })
      .optional_path("load_map",
                     "Folder to read aps.csv and radiomap.csv from before the first scan.",
                     [](O& o) -> std::optional<std::string>& { return o.load_map; })
      .optional_path("estimates_file",
                     "CSV written at the end, one line per tracked scan: its fix, NN and WKNN "
                     "estimates, the WKNN neighbours (fingerprint times; weights) and the truth "
                     "nearest in time (scoring only), e.g. to score building and floor on "
                     "UJIIndoorLoc or to compare runs scan by scan.",
                     [](O& o) -> std::optional<std::string>& { return o.estimates_file; })
      .integer("report_aps", "", 0, 1e6,
               "When at most this many APs are mapped, each one's estimate goes into metrics "
               "as ap.<id>.{x_m,y_m,p0_dbm,eta,sigma_db,observations}.",
               [](O& o) -> int& { return o.report_aps; })
      .optional_numbers("truth_ap", "m",
                        "Known [x, y] of the (single) access point, e.g. herolab's [9, 0]: adds "
                        "ap.<id>.error_m for each reported AP and ap_error_mean_m.",
                        [](O& o) -> std::optional<std::vector<double>>& { return o.truth_ap; })
      .number("score_max_dt_s", "s", 0, 1e6,
              "A tracked scan is scored against truth at most this far in time.",
              [](O& o) -> double& { return o.score_max_dt_s; });
  return b;
}

}  // namespace

Schema wifi_rssi_schema() { return binding().schema(); }

WifiRssiOptions read_wifi_rssi_options(const Config& c) {
  WifiRssiOptions o = binding().read(c);
  o.mapping.rssi_weighted_init = o.init == "rssi_weighted_mean";
  o.gp.locator.min_aps = o.tracking.min_aps;
  return o;
}

}  // namespace wisp::wifi
