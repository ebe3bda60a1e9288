#pragma once
// Single-scan location against a GP radio map: the scan is scored as one joint likelihood,
// Σ log N(rssi_i; μ_i(x), σ_i²(x)) over its readings of mapped APs, on a grid of positions
// over the mapped area (so no fix can lie off the floor), and the fix is the posterior mean
// with the posterior covariance. A scan that two places explain alike gets a covariance that
// spans both, not a confident pick of one.
//
// The readings of one scan are not independent (the body, the phone's offset, the same
// multipath), so the summed log-likelihood is divided by a temperature τ ≥ 1: the
// posterior's spread is then what the errors are. τ is estimated from the survey
// (fix_calibration.hpp); 1 treats the readings as independent.
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "gp_radio_map.hpp"
#include "wisp/walkable_area.hpp"
#include "scan_filter.hpp"

namespace wisp::wifi {

struct GpLocatorOptions {
  /// Side of a cell of the likelihood grid. The posterior mean interpolates between cells,
  /// and each cell adds its own spread, grid_m² / 12, to the covariance. 0: a quarter of the
  /// GP's length scale (its mean changes little within that).
  double grid_m = 0.0;
  /// The grid covers the mapped area: the box of every AP's mapping readings grown by this.
  double domain_margin_m = 5.0;
  /// Where to look: where the boxes of the readings of the scan's strongest this many mapped
  /// APs, each grown by 3 ℓ, overlap (a reading that strong was heard near them all); their
  /// union if they do not.
  int region_aps = 3;
  /// Where a walker can be: cells farther than this from every mapping reading's position
  /// carry no posterior weight (the survey walked the corridors; the shops and voids between
  /// them are not where a fix belongs). 0: every cell of the mapped area.
  double walked_radius_m = 0.0;
  /// Where a walker can stand, from the building's plan (ILC's geojson: its outline less its
  /// shops): a cell none of whose 3 × 3 sample points is walkable carries no posterior weight.
  /// Null: everywhere.
  std::shared_ptr<const WalkableArea> walkable;
  /// Fewer readings of mapped APs: no fix.
  int min_aps = 3;
  /// τ, the summed log-likelihood's divisor.
  double temperature = 1.0;
  /// Weight farther than this from the best cell counts toward a scan being multi-modal.
  double mode_distance_m = 10.0;
  /// ...when it is at least this fraction of the posterior.
  double mode_mass = 0.05;
};

/// The joint log-likelihood of one scan at each cell of its region (τ = 1).
struct ScanLikelihood {
  std::vector<Eigen::Vector2d> cells;
  std::vector<double> log_likelihood;
  int aps_used = 0;
  double cell_m = 0;  ///< side of a cell
};

struct GpFix {
  bool ok = false;  ///< false: too few mapped APs; nothing else is set
  Eigen::Vector2d position = Eigen::Vector2d::Zero();   ///< posterior mean
  Eigen::Matrix2d covariance = Eigen::Matrix2d::Zero(); ///< posterior covariance, m²
  Eigen::Vector2d best_cell = Eigen::Vector2d::Zero();  ///< the most likely cell
  int aps_used = 0;
  bool multimodal = false;  ///< mode_mass of the posterior lies mode_distance_m from best_cell
};

/// The fix from a likelihood grid at temperature τ (uses the options' mode keys).
GpFix posterior_fix(const ScanLikelihood& l, double temperature, const GpLocatorOptions& options);

class GpLocator {
 public:
  /// Tabulates every AP's prediction over the mapped area's grid once (the map is fixed
  /// while it tracks).
  GpLocator(const GpRadioMap& map, const ApMapper& mapper, GpLocatorOptions options,
            const std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& floor_box);

  /// Not safe to call from two threads at once (it fills the tables' wall-loss caches): one
  /// locator a thread.
  ScanLikelihood likelihood(const std::vector<UsableReading>& scan) const;
  GpFix locate(const std::vector<UsableReading>& scan, double temperature) const {
    return posterior_fix(likelihood(scan), temperature, options_);
  }

  /// The grid's cell size in use (grid_m, or its default from the length scale).
  double cell_m() const { return options_.grid_m; }
  /// The grid's corners (cell centres run from lo + grid/2).
  const Eigen::Vector2d& lo() const { return lo_; }
  const Eigen::Vector2d& hi() const { return hi_; }

 private:
  struct Table {
    int i0 = 0, j0 = 0, ni = 0, nj = 0;  ///< cells [i0, i0+ni) × [j0, j0+nj) of the grid
    std::vector<float> mean, inv_variance, half_log_variance;
    double prior_inv_variance = 0, prior_half_log_variance = 0;
    const ApEstimate* fit = nullptr;  ///< the mean function beyond the table
    /// With a floor plan: the walls' loss from the AP to each grid cell (i * cells_y + j),
    /// filled as scans first need it (NaN until then); a wall loss through a mall's thousand
    /// walls costs far more than the rest of a cell's likelihood.
    mutable std::vector<float> wall_loss_db;
  };
  Eigen::Vector2d centre(int i, int j) const;
  // The constructor's steps, in its order. The grid over the mapped area (within the floor
  // box): false when nothing was mapped.
  bool set_grid(const ApMapper& mapper,
                const std::optional<std::pair<Eigen::Vector2d, Eigen::Vector2d>>& floor_box);
  /// Only cells within walked_radius_m of a reading are allowed.
  void allow_walked_cells(const ApMapper& mapper);
  /// Of the allowed cells, only those the walkable area reaches.
  void keep_walkable_cells();
  /// Each AP's GP predictions over the cells its support covers.
  void build_tables(const ApMapper& mapper);
  /// The AP's mean function (path-loss fit less the walls) at a cell outside its table.
  double mean_beyond_table(const Table& t, int i, int j) const;

  const GpRadioMap& map_;
  GpLocatorOptions options_;
  Eigen::Vector2d lo_, hi_;
  int cells_x_ = 0, cells_y_ = 0;
  std::map<std::string, Table> tables_;
  /// Per cell (i * cells_y + j): a walker can be there (within walked_radius_m of a reading,
  /// on the walkable area); empty: every cell.
  std::vector<char> allowed_;
};

}  // namespace wisp::wifi
