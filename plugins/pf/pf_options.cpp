#include "pf_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::pf {
namespace {

using O = PfOptions;

// Long by design: the options' table, one binding a key; split, the table would scatter.
const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .integer("particles", "", 1, 1e7, "Particles in the filter.",
               [](O& o) -> int& { return o.particles; })
      .integer("threads", "", 1, 256,
               "Threads over particles; any count gives the same output (each particle's draws "
               "come from its own stream).",
               [](O& o) -> int& { return o.threads; })
      .number("resample_ess_fraction", "", 0, 1,
              "Resample (low variance) when the effective sample size falls below this "
              "fraction of the particles.",
              [](O& o) -> double& { return o.resample_ess_fraction; })
      .number("radius_mass", "", 0.01, 1,
              "Mass of the weight whose radius about the mean is reported (Lim: 0.95).",
              [](O& o) -> double& { return o.radius_mass; })
      .number("convergence_radius_m", "m", 0, 1e6,
              "Converged once that radius is at most this (metric converged_at_s).",
              [](O& o) -> double& { return o.convergence_radius_m; })
      .choice("init", {"uniform", "origin", "first_fix"},
              "Start: `uniform` over the floor plan's walkable area (global localisation; needs "
              "floor_plan.file or floor_plan.bounds), `origin`, or `first_fix` (around the "
              "first PoseFix, heading uniform).",
              [](O& o) -> std::string& { return o.init; })
      .number("init_x_m", "m", -1e9, 1e9, "x of an origin start.",
              [](O& o) -> double& { return o.init_x_m; })
      .number("init_y_m", "m", -1e9, 1e9, "y of an origin start.",
              [](O& o) -> double& { return o.init_y_m; })
      .number("init_theta_rad", "rad", -10, 10, "Heading of an origin start.",
              [](O& o) -> double& { return o.init_theta_rad; })
      .number("init_sigma_xy_m", "m", 0, 1e6, "Spread of an origin / first_fix start.",
              [](O& o) -> double& { return o.init_sigma_xy_m; })
      .number("init_sigma_theta_rad", "rad", 0, 10, "Heading spread of an origin start.",
              [](O& o) -> double& { return o.init_sigma_theta_rad; })
      .choice("motion", {"auto", "relative_pose", "human"},
              "`auto`: the measured relative motion (odometry, PDR) once any arrives, the human "
              "model until then; or only one of them.",
              [](O& o) -> std::string& { return o.motion; })
      .number("human.speed_mps", "m/s", 0, 10, "Human model: mean walking speed.",
              [](O& o) -> double& { return o.human.speed_mps; })
      .number("human.speed_sigma_mps", "m/s", 0, 10, "Human model: spread of the speed.",
              [](O& o) -> double& { return o.human.speed_sigma_mps; })
      .number("human.step_s", "s", 0.01, 100,
              "Human model: the walk between two observations is drawn in sub-steps of at most "
              "this long.",
              [](O& o) -> double& { return o.human.step_s; })
      .number("human.p_left", "", 0, 1, "Human model: probability of a left turn a sub-step.",
              [](O& o) -> double& { return o.human.p_left; })
      .number("human.p_right", "", 0, 1, "Human model: probability of a right turn.",
              [](O& o) -> double& { return o.human.p_right; })
      .number("human.p_back", "", 0, 1, "Human model: probability of turning back.",
              [](O& o) -> double& { return o.human.p_back; })
      .number("human.ahead_sigma_rad", "rad", 0, 10,
              "Human model: heading change of a sub-step ahead.",
              [](O& o) -> double& { return o.human.ahead_sigma_rad; })
      .number("human.turn_sigma_rad", "rad", 0, 10,
              "Human model: spread of a turn about ±90° or 180°.",
              [](O& o) -> double& { return o.human.turn_sigma_rad; })
      .flag("human.rss_gradient",
            "Human model: direction of travel from RSS gradients (Lim). An AP whose reading "
            "rose (fell) from one scan to the next by more than √2 σ says the walker came nearer "
            "to (went away from) where the particle's own map puts it; each particle's next turn "
            "(ahead, left, right, back) is drawn in proportion to its probability times the "
            "probability of every such AP's trend (rise, fall or neither) had the walker gone "
            "that way at human.speed_mps since the last scan (log-distance model, the readings' "
            "σ). An AP the particle has not mapped gives no bias.",
            [](O& o) -> bool& { return o.human.rss_gradient; })
      .number("break_sigma_m", "m", 0, 1e9,
              "A relative motion whose position standard deviation exceeds this is a break "
              "(the walker may be anywhere, e.g. pdr's gap between walks): the filter starts "
              "again, as at its first observation.",
              [](O& o) -> double& { return o.break_sigma_m; })
      .number("motion_min_sigma_m", "m", 0, 100,
              "Floor of the sampled position noise of a relative motion.",
              [](O& o) -> double& { return o.motion_min_sigma_m; })
      .number("motion_min_sigma_rad", "rad", 0, 10,
              "Floor of the sampled heading noise of a relative motion.",
              [](O& o) -> double& { return o.motion_min_sigma_rad; })
      .choice("loss.kind", {"none", "huber", "cauchy"},
              "Robust loss on each whitened residual in the log-likelihood.",
              [](O& o) -> std::string& { return o.loss; })
      .number("loss.scale", "sigma", 0.01, 1e6, "Scale of the robust loss.",
              [](O& o) -> double& { return o.loss_scale; })
      .number("path_loss.p0_dbm", "dBm", -200, 50,
              "P(d0) of a known AP whose map entry has none.",
              [](O& o) -> double& { return o.p0_dbm; })
      .number("path_loss.eta", "", 0.1, 10, "η of a known AP whose map entry has none.",
              [](O& o) -> double& { return o.eta; })
      .number("path_loss.d0_m", "m", 1e-6, 1e3, "Reference distance of P(d0).",
              [](O& o) -> double& { return o.d0_m; })
      .number("path_loss.min_distance_m", "m", 0, 1e3,
              "Distance floor of the RSSI model (as in the graph and the EKF).",
              [](O& o) -> double& { return o.min_distance_m; })
      .number("ap_height_m", "m", 0, 1e3, "Height of the APs above the receiver.",
              [](O& o) -> double& { return o.ap_height_m; })
      .flag("slam.enabled",
            "Survey-free WiFi SLAM: each particle learns every AP that is not in map.file from "
            "its own path (position and P(d0), an EKF per AP and particle; η is path_loss.eta) "
            "and is weighed by how well its map predicts each reading.",
            [](O& o) -> bool& { return o.slam; })
      .integer("slam.min_readings", "", 3, 1e6,
               "Readings before a learned AP is trilaterated from the filter's mean positions "
               "(core's initialise_landmark) and handed to every particle.",
               [](O& o) -> int& { return o.slam_min_readings; })
      .number("slam.min_spread_m", "m", 0, 1e4,
              "...and their positions' spread across their main direction (from points near a "
              "line an AP and its mirror image fit alike).",
              [](O& o) -> double& { return o.slam_min_spread_m; })
      .choice("slam.placement", {"mean", "particle"},
              "Where a new AP's first readings are placed to trilaterate it: `mean`, at the "
              "filter's mean position (one start for every particle, only while the 95 % radius "
              "is within convergence_radius_m), or `particle`, at each particle's own position "
              "(each particle trilaterates its own start from its own path, as FastSLAM "
              "initialises a landmark per particle).",
              [](O& o) -> std::string& { return o.slam_placement; })
      .number("slam.p0_prior_dbm", "dBm", -200, 50, "Prior mean of a learned AP's P(d0).",
              [](O& o) -> double& { return o.ap_slam.p0_prior_dbm; })
      .number("slam.p0_prior_sigma_db", "dB", 0.01, 100, "Prior spread of a learned AP's P(d0).",
              [](O& o) -> double& { return o.ap_slam.p0_prior_sigma_db; })
      .number("slam.init_sigma_m", "m", 0, 1e4,
              "Spread of a learned AP's position when handed to the particles.",
              [](O& o) -> double& { return o.ap_slam.init_sigma_m; })
      .number("slam.gate_sigma", "sigma", 0.1, 1e3,
              "A reading this many predicted sigmas off a particle's AP updates nothing and "
              "costs the particle a bounded penalty.",
              [](O& o) -> double& { return o.ap_slam.gate_sigma; })
      .choice("radio.likelihood", {"rss", "rank"},
              "How a scan weighs a particle: `rss`, each reading by its whitened residual; or "
              "`rank` (Lim's ranked radio map), the order of the scan's APs by strength against "
              "the order the particle's map predicts: the product over neighbours in the "
              "observed order of Φ((μ_a − μ_b) / √(S_a + S_b)), the map's predictive means and "
              "variances (½ for a pair with an AP the particle has not mapped), each through "
              "loss.kind. Blind to an offset common to every reading (a phone's gain). Known "
              "and learned APs alike; the learned maps are updated as with `rss`.",
              [](O& o) -> std::string& { return o.radio_likelihood; })
      .flag("radio.walls",
            "Multi-wall model: an RSSI's prediction loses the losses of the floor plan's walls "
            "between AP and particle (Motley-Keenan, as wifi_rssi's model.floor_plan).",
            [](O& o) -> bool& { return o.radio_walls; })
      .number("radio.wall_loss_db", "dB", 0, 100,
              "Loss of one crossing of a wall that the floor plan gives none.",
              [](O& o) -> double& { return o.wall_loss_db; })
      .number("radio.wall_grid_m", "m", 0.01, 100,
              "A particle's wall loss is that of the centre of its cell of this size (computed "
              "once per AP and cell).",
              [](O& o) -> double& { return o.wall_grid_m; })
      .optional_path("floor_plan.file",
                     "YAML with a walls: list (a simulator world file is one): a particle whose "
                     "step crosses a wall, or leaves the walls' box, is killed; the box is where "
                     "a uniform start draws.",
                     [](O& o) -> std::optional<std::string>& { return o.floor_plan_file; })
      .optional_numbers("floor_plan.bounds", "m",
                        "[x_min, y_min, x_max, y_max] of the walkable box (default: the walls' "
                        "box).",
                        [](O& o) -> std::optional<std::vector<double>>& {
                          return o.floor_plan_bounds;
                        })
      .optional_path("map.file",
                     "Known landmarks (CSV with id/ap_id/bssid, x, y[, z, p0_dbm, eta]): APs for "
                     "Rssi, beacons for Range (wisp/landmark_map.hpp).",
                     [](O& o) -> std::optional<std::string>& { return o.map_file; })
      .optional_path("trace_file",
                     "CSV written at the end, one line per observation time: "
                     "t_s,x_m,y_m,theta_rad,radius_m,ess,resampled.",
                     [](O& o) -> std::optional<std::string>& { return o.trace_file; })
      .optional_path("cloud_file",
                     "CSV of the particle cloud at each of cloud_times_s: "
                     "t_s,x_m,y_m,theta_rad,weight.",
                     [](O& o) -> std::optional<std::string>& { return o.cloud_file; })
      .numbers("cloud_times_s", "s",
               "Times (of the run's clock) at whose first observation the cloud is written.",
               [](O& o) -> std::vector<double>& { return o.cloud_times_s; });
  return b;
}

}  // namespace

Schema pf_schema() { return binding().schema(); }

PfOptions read_pf_options(const Config& c) {
  PfOptions o = binding().read(c);
  // The turns' probabilities are a mixture's with "ahead" the rest.
  if (o.human.p_left + o.human.p_right + o.human.p_back > 1)
    c.fail("human.p_back", "expected human.p_left + human.p_right + human.p_back <= 1, found " +
                               std::to_string(o.human.p_left + o.human.p_right + o.human.p_back));
  // The learned APs share the known ones' model.
  o.ap_slam.eta = o.eta;
  o.ap_slam.d0_m = o.d0_m;
  o.ap_slam.min_distance_m = o.min_distance_m;
  o.ap_slam.ap_height_m = o.ap_height_m;
  return o;
}

}  // namespace wisp::pf
