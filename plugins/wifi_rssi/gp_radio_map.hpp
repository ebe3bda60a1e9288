#pragma once
// A radio map that is more than a log-distance cone: each AP's RSSI is its fitted path-loss
// model (with the floor plan's wall losses, when there is one) plus a zero-mean Gaussian
// process over the residuals of its mapping readings (Ferris et al. 2007). The GP's
// predictive variance says where the map knows the AP and where it is only guessing, so a
// scan's likelihood weighs each reading by how well the map knows it there.
//
// The kernel is squared-exponential, k(a, b) = σ_f² exp(−|a − b|² / 2ℓ²), with a white
// reading noise σ_n². The three hyperparameters are shared by all APs and estimated from the
// mapping readings by maximising their pooled marginal likelihood; a reading's residual is
// what the AP's own path-loss fit leaves.
#include <map>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "ap_mapper.hpp"

namespace wisp::wifi {

struct GpRadioMapOptions {
  /// Readings of one AP are averaged per square cell of this size before the GP sees them
  /// (a walker's readings come in clumps): the GP costs O(n³) in the cells, not the readings,
  /// and a cell's noise is σ_n² over its reading count.
  double bin_m = 1.0;
  /// An AP with more cells than this is binned coarser until it has at most this many.
  int max_bins = 400;
  /// Candidate values of the hyperparameters; the pooled marginal likelihood picks one of
  /// each. A single value fixes it.
  std::vector<double> length_m = {2, 4, 8, 16};
  std::vector<double> signal_sigma_db = {2, 3, 5, 8};
  std::vector<double> noise_sigma_db = {2, 3, 5, 7};
  /// The hyperparameters are estimated on at most this many APs (those with the most cells):
  /// they are shared, and more APs change them little but cost O(n³) each.
  int estimation_aps = 300;
  /// An AP needs this many cells of readings to get a GP; with fewer its prediction is the
  /// path-loss model alone, with the prior variance σ_f² + σ_n², and GpLocator leaves it out
  /// (a cone fitted to a few cells says little about where else it is heard).
  int min_cells = 3;
};

/// The hyperparameters in use, and the pooled negative log marginal likelihood that chose them.
struct GpHyperparameters {
  double length_m = 8, signal_sigma_db = 5, noise_sigma_db = 5;
  double negative_log_likelihood = 0;
  size_t aps = 0, cells = 0;  ///< behind the estimate
};

/// One AP's prediction at a point: RSSI mean and variance (dB, dB²).
struct RssiPrediction {
  double mean_dbm = 0;
  double variance_db2 = 0;
};

class GpRadioMap {
 public:
  /// Builds the GP of every mapped AP of `mapper` (its fit is the GP's mean) from its
  /// readings. `model` is the path-loss model's geometry (d0, distance floor, height, walls).
  GpRadioMap(const ApMapper& mapper, const RssiModelOptions& model, GpRadioMapOptions options);

  /// The prediction of `ap` at `receiver`. An AP the map does not know has none: the caller
  /// checks `knows` first.
  RssiPrediction predict(const std::string& ap, const Eigen::Vector2d& receiver) const;
  /// The same at many points at once (rows of `points`), as matrix products.
  void predict(const std::string& ap, const Eigen::MatrixX2d& points, Eigen::VectorXd* mean,
               Eigen::VectorXd* variance) const;
  /// Beyond this distance from every cell of its readings the GP adds nothing (its kernel is
  /// below e^-4.5 of σ_f² there): the prediction is the path-loss model with the prior
  /// variance. 3 ℓ.
  double reach_m() const { return 3.0 * hyper_.length_m; }
  /// σ_f² + σ_n²: the variance of a prediction where the GP knows nothing.
  double prior_variance_db2() const;
  /// The GP's mean function: the AP's path-loss fit (less the walls between) at `receiver`.
  double path_loss_at(const ApEstimate& ap, const Eigen::Vector2d& receiver) const;
  /// The same before the walls' losses; path_loss_at = this − wall_loss_db.
  double cone_at(const ApEstimate& ap, const Eigen::Vector2d& receiver) const;
  double wall_loss_db(const ApEstimate& ap, const Eigen::Vector2d& receiver) const {
    return model_.wall_loss_db(ap.position, receiver);
  }
  bool has_walls() const { return model_.floor_plan != nullptr; }
  const ApEstimate& fit(const std::string& ap) const { return aps_.at(ap).fit; }
  bool knows(const std::string& ap) const { return aps_.count(ap) > 0; }
  /// Whether the AP has readings enough for a GP (min_cells).
  bool has_gp(const std::string& ap) const {
    const auto it = aps_.find(ap);
    return it != aps_.end() && it->second.has_gp;
  }

  /// The box the AP's readings were taken in, grown by `margin_m` on each side.
  void support(const std::string& ap, double margin_m, Eigen::Vector2d* lo,
               Eigen::Vector2d* hi) const;

  const GpHyperparameters& hyperparameters() const { return hyper_; }
  size_t aps() const { return aps_.size(); }
  size_t aps_with_gp() const;

  /// Pooled negative log marginal likelihood of the residual cells of `aps` under the given
  /// hyperparameters (exposed for tests against a hand computation).
  struct Cells {
    Eigen::MatrixX2d xy;      ///< cell centres (mean of their readings' positions)
    Eigen::VectorXd residual; ///< mean residual of the cell's readings, dB
    Eigen::VectorXd count;    ///< readings in the cell
  };
  static double negative_log_likelihood(const std::vector<const Cells*>& aps, double length_m,
                                        double signal_sigma_db, double noise_sigma_db);

 private:
  struct ApGp {
    ApEstimate fit;
    Cells cells;
    Eigen::VectorXd alpha;    ///< (K + N)⁻¹ r
    Eigen::MatrixXd l_inv;    ///< inverse of K + N's Cholesky factor, for the variance
    Eigen::Vector2d lo, hi;   ///< box of its cells
    bool has_gp = false;
  };
  RssiModelOptions model_;
  GpRadioMapOptions options_;
  GpHyperparameters hyper_;
  std::map<std::string, ApGp> aps_;
};

}  // namespace wisp::wifi
