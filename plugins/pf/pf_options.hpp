#pragma once
// Every key of the particle filter, declared once (wisp/option_binding.hpp).
#include <optional>
#include <string>
#include <vector>

#include "ap_beliefs.hpp"
#include "motion_model.hpp"
#include "wisp/config.hpp"

namespace wisp::pf {

struct PfOptions {
  /// Particles in the filter.
  int particles = 2000;
  /// Threads over particles. The draws of a particle do not depend on the thread that makes
  /// them, so any count gives the same output.
  int threads = 1;
  /// Resample when the effective sample size falls below this fraction of the particles.
  double resample_ess_fraction = 0.5;
  /// Mass of the weight whose radius about the mean is reported (Lim: 95 %).
  double radius_mass = 0.95;
  /// The filter has converged once that radius is at most this, m (metric converged_at_s).
  double convergence_radius_m = 5.0;
  /// Start: `uniform` over the floor plan's walkable area (global localisation), `origin`
  /// (the run's frame starts at the robot), or `first_fix` (around the first PoseFix).
  std::string init = "uniform";
  double init_sigma_xy_m = 1.0;      ///< origin / first_fix: spread of the start
  double init_x_m = 0, init_y_m = 0, init_theta_rad = 0;  ///< origin: where the start is
  double init_sigma_theta_rad = 0.1; ///< origin: spread of the heading (first_fix: uniform)
  /// `auto`: the measured relative motion once any arrives, the human model until then;
  /// `relative_pose` or `human` only.
  std::string motion = "auto";
  HumanMotionOptions human;
  /// A relative motion whose position standard deviation exceeds this, m, is a break (the
  /// walker may be anywhere: the next walk): the filter starts again at the next observation.
  double break_sigma_m = 100.0;
  double motion_min_sigma_m = 0.01;    ///< floor of the sampled noise of a relative motion
  double motion_min_sigma_rad = 0.002;
  std::string loss = "cauchy";  ///< robust loss on every whitened residual
  double loss_scale = 3.0;      ///< in sigmas
  double p0_dbm = -40, eta = 2.0, d0_m = 1.0, min_distance_m = 1.0, ap_height_m = 0.0;
  /// Survey-free: an AP not in map.file is learned by each particle from its own path.
  bool slam = false;
  int slam_min_readings = 5;  ///< readings before a learned AP is trilaterated
  /// Their positions' spread across their main direction, m: from points near a line, an AP
  /// and its mirror image fit alike.
  double slam_min_spread_m = 3.0;
  /// Where a new AP's first readings are placed for its trilateration: `mean`, the filter's
  /// mean position (one start shared by every particle, only while the cloud is converged), or
  /// `particle`, each particle's own position (each particle trilaterates its own start, as
  /// FastSLAM initialises a landmark per particle; the map can grow while the cloud is spread).
  std::string slam_placement = "mean";
  ApSlamOptions ap_slam;
  /// How a scan's readings weigh a particle: `rss`, each by its whitened residual, or `rank`,
  /// their order by strength against the order the particle's map predicts (Lim's ranked
  /// radio map, rank_likelihood.hpp).
  std::string radio_likelihood = "rss";
  /// Multi-wall model: the floor plan's walls between AP and particle lower the prediction.
  bool radio_walls = true;
  double wall_loss_db = 3.0;  ///< loss of a wall whose plan gives none
  double wall_grid_m = 0.5;   ///< cell of the cached wall losses
  /// The walls (a floor plan or world file) and the walkable box, either or both.
  std::optional<std::string> floor_plan_file;
  std::optional<std::vector<double>> floor_plan_bounds;
  std::optional<std::string> map_file;  ///< known landmarks
  /// CSVs written at the end: the filter's trace, and its cloud at each of cloud_times_s.
  std::optional<std::string> trace_file, cloud_file;
  std::vector<double> cloud_times_s;
};

Schema pf_schema();
PfOptions read_pf_options(const Config& config);

}  // namespace wisp::pf
