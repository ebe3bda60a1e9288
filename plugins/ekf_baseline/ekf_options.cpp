#include "ekf_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::ekf {
namespace {

using O = EkfOptions;

const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .number("initial.sigma_xy_m", "m", 1e-9, 1e6,
              "Standard deviation of the first pose's position (the start defines the frame).",
              [](O& o) -> double& { return o.initial_sigma_xy_m; })
      .number("initial.sigma_theta_rad", "rad", 1e-9, 10,
              "Standard deviation of the first pose's heading.",
              [](O& o) -> double& { return o.initial_sigma_theta_rad; })
      .number("process_noise.sigma_xy_m", "m/sqrt(s)", 0, 1e3,
              "Random-walk position noise per sqrt(second), used only while no odometry drives "
              "the prediction (e.g. WiFi fixes alone).",
              [](O& o) -> double& { return o.process_sigma_xy_m; })
      .number("process_noise.sigma_theta_rad", "rad/sqrt(s)", 0, 10,
              "Random-walk heading noise per sqrt(second) without odometry.",
              [](O& o) -> double& { return o.process_sigma_theta_rad; })
      .number("path_loss.p0_dbm", "dBm",
              "P(d0) of every AP (the prior mean when path_loss.estimate is on).",
              [](O& o) -> double& { return o.path_loss.p0_dbm; })
      .number("path_loss.eta", "", 0.1, 10, "Path-loss exponent η.",
              [](O& o) -> double& { return o.path_loss.eta; })
      .number("path_loss.d0_m", "m", 1e-6, 1e3, "Reference distance d0.",
              [](O& o) -> double& { return o.path_loss.d0_m; })
      .number("path_loss.min_distance_m", "m", 0, 1e3,
              "Distance floor of the RSSI model (as in the graph backend).",
              [](O& o) -> double& { return o.min_distance_m; })
      .flag("path_loss.estimate", "Put each AP's P(d0) in the state (η stays global).",
            [](O& o) -> bool& { return o.estimate_p0; })
      .number("path_loss.p0_prior_sigma", "dB", 1e-6, 100,
              "Initial standard deviation of a per-AP P(d0).",
              [](O& o) -> double& { return o.p0_prior_sigma_db; })
      .number("ap_height_m", "m", "Height of the APs above the receiver.",
              [](O& o) -> double& { return o.ap_height_m; })
      .integer("landmark.min_observations", "", 3, 1e6,
               "Readings buffered before a new landmark is trilaterated.",
               [](O& o) -> int& { return o.landmark_min_observations; })
      .number("landmark.min_baseline_m", "m", 0, 1e6,
              "Spread (bounding-box diagonal) of the reading positions before initialising.",
              [](O& o) -> double& { return o.landmark_min_baseline_m; })
      .number("landmark.min_spread_m", "m", 0, 1e6,
              "Spread of the reading positions across their main direction (no mirror images).",
              [](O& o) -> double& { return o.landmark_min_spread_m; })
      .number("landmark.max_init_dop", "", 0, 1e9,
              "Largest dilution of precision accepted from trilateration.",
              [](O& o) -> double& { return o.landmark_max_init_dop; })
      .number("gate_probability", "", 0.5, 1,
              "Mahalanobis gate: an update whose innovation is less likely than this under its "
              "χ² distribution (dof = rows) is rejected and counted; 1 disables the gate.",
              [](O& o) -> double& { return o.gate_probability; })
      .flag("prefilter.enabled",
            "Clamp each RSSI reading to the range the odometry allows since the AP's previous "
            "reading (seed paper).",
            [](O& o) -> bool& { return o.prefilter; })
      .number("prefilter.slack_m", "m", 0, 1e6,
              "Allowance added to the distance driven, for the model's own error.",
              [](O& o) -> double& { return o.prefilter_slack_m; })
      .structured("map.landmarks", ValueType::kList, "[]", "m",
                  "Known landmarks (localisation on a given map): a list of {id, position: [x, "
                  "y], p0_dbm (optional, APs)}; their readings update the robot from the start, "
                  "never buffered or trilaterated.")
      .optional_path("map.file",
                     "Known landmarks from a CSV (id/ap_id/bssid, x, y[, p0_dbm]; "
                     "wisp/landmark_map.hpp), as map.landmarks; an entry's eta is not used (the "
                     "EKF's η is global).",
                     [](O& o) -> std::optional<std::string>& { return o.map_file; })
      .number("map.sigma_m", "m", 0, 1e6,
              "Standard deviation of the known landmarks' positions: 0 holds them fixed (not in "
              "the state); > 0 puts them in the state with this prior, uncorrelated with the "
              "robot.",
              [](O& o) -> double& { return o.map_sigma_m; });
  return b;
}

}  // namespace

Schema ekf_schema() { return binding().schema(); }

EkfOptions read_ekf_options(const Config& c) { return binding().read(c); }

}  // namespace wisp::ekf
