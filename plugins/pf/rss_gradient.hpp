#pragma once
// Lim's direction of travel from RSS gradients (human.rss_gradient). Between two consecutive
// scans, an AP whose reading rose by more than noise explains says the walker came nearer to
// it, one whose reading fell says they went away. For one particle, given where its own map
// puts the AP, that is evidence about the heading: the human model's turn (ahead, left, right,
// back) is then drawn in proportion to its probability times the probability of every AP's
// observed trend had the walker been going that way (the walker keeps a heading from one scan
// to the next far more often than not, which is the human model's own premise). An AP the
// particle has not mapped says nothing to it. Nothing is fitted: the test's threshold and the
// probabilities come from the readings' σ and the path-loss model. Approximations: the AP is
// taken at its map's mean (a learned AP's spread is not carried into the probabilities), the
// change is the log-distance model's alone (walls the step crosses are not counted), and each
// AP's trend is taken as independent of the others' and of the weights the same readings give.
#include <Eigen/Core>

#include "likelihood.hpp"
#include "motion_model.hpp"

namespace wisp::pf {

enum class RssTrend { kFalling, kFlat, kRising };

/// The trend of an AP's reading from one scan to the next: a change beyond √2 σ (the standard
/// deviation of the difference of two readings of noise σ each) is a rise or a fall; within
/// it, flat.
RssTrend rss_trend(double before_dbm, double now_dbm, double sigma_db);

/// One AP's trend between the last two scans.
struct TrendCue {
  size_t ap = 0;         ///< index of a known AP, or of a learned one
  bool learned = false;  ///< which of the two
  RssTrend trend = RssTrend::kFlat;
  double sigma_db = 1;   ///< the readings' σ (> 0)
};

/// log P(trend) for a walker now at `at` who came `step_m` along heading `psi` (from
/// at − step_m (cos ψ, sin ψ)), from an AP at `ap` with path-loss exponent `eta` under `model`
/// (its height and distance floor): the change the log-distance model predicts (P(d0) cancels)
/// plus the difference's noise √2 σ, tested as rss_trend tests. Not finite when a position is
/// on the AP with no distance floor or height (turn_odds then keeps the prior).
double log_trend_probability(RssTrend trend, const Eigen::Vector2d& at, double psi,
                             const Eigen::Vector2d& ap, double step_m, double sigma_db,
                             double eta, const RadioModel& model);

/// Adds one cue's evidence to each branch of the human model's turn from heading `theta`
/// (ahead θ, left θ + π/2, right θ − π/2, back θ + π).
void add_turn_evidence(TurnEvidence& evidence, const TrendCue& cue, const Eigen::Vector2d& at,
                       double theta, const Eigen::Vector2d& ap, double step_m, double eta,
                       const RadioModel& model);

}  // namespace wisp::pf
