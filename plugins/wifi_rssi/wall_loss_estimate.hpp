#pragma once
// The loss of one wall crossing, estimated from the mapping readings instead of set by hand.
// With each AP's position held, a reading's residual (its RSSI less the fit's log-distance
// prediction, plus the losses of walls that carry their own) is that AP's P(d0) and η error
// less L·k, k its crossings of walls without a loss of their own. L is the slope of residual
// on k within each AP once both are residualised on [1, log10 d] (so what the AP's own P(d0)
// and η explain is not counted as the walls'), pooled over APs, with Huber weights on the
// readings (shadowing and cached readings have heavy tails).
// The fits themselves hold part of the walls' loss (η and the position bend to it), so
// fit_wall_loss re-solves the map at the new L and estimates again.
#include <cstddef>

#include "ap_mapper.hpp"
#include "model.hpp"

namespace wisp::wifi {

struct WallLossOptions {
  /// The estimate is clamped to [0, max_loss_db]: a wall cannot amplify.
  double max_loss_db = 30;
  /// Huber threshold, in robust standard deviations (MAD) of the residuals.
  double huber_sigma = 1.5;
  /// Reweighting rounds of the Huber fit.
  int iterations = 5;
  /// Fewer readings than this whose crossings differ within their AP: no estimate.
  size_t min_readings = 30;
  /// Rounds of fit_wall_loss: estimate, re-solve the map at it.
  int rounds = 2;
};

struct WallLossEstimate {
  bool ok = false;                ///< false: too few readings vary in their crossings
  double loss_db = 0;             ///< per crossing of a wall without its own loss
  double standard_error_db = 0;   ///< of loss_db, from the weighted residuals
  size_t readings = 0, aps = 0;   ///< behind it: those of APs whose readings differ in k
};

/// Estimates the default wall loss of `model.floor_plan` from every mapped AP of `mapper` and
/// its readings (needs a floor plan; without one, or without walls of the default, !ok).
WallLossEstimate estimate_wall_loss(const ApMapper& mapper, const RssiModelOptions& model,
                                    const WallLossOptions& options = {});

/// `options.rounds` times: estimates the loss, gives `model` a floor plan with it as its
/// default and re-solves `mapper` under `model`. Returns the last estimate; when one is !ok,
/// model and mapper stay as they were at that round.
WallLossEstimate fit_wall_loss(ApMapper& mapper, RssiModelOptions& model,
                               const WallLossOptions& options = {});

}  // namespace wisp::wifi
