#pragma once
// A front end's planar positions (fixes, fingerprint baselines) scored against the truth:
// the error of each, and the summary statistics of the paper's tables in metrics.
#include <string>
#include <vector>

#include "wisp/evaluators/planar_truth.hpp"
#include "wisp/evaluators/truth_frame.hpp"
#include "wisp/plugin.hpp"

namespace wisp {

/// The error (metres) of each position, moved into the truth's frame, against the truth
/// nearest in time; positions with no truth near enough in time are left out.
std::vector<double> position_errors(const PlanarTruth& truth, const TruthFrame& frame,
                                    const std::vector<StampedPosition2>& positions);

/// Writes <prefix>_rmse_m, _mean_m, _median_m, _std_m, _min_m, _max_m and _count of `errors`
/// (metres) into `m`; only the count when there are none.
void put_position_error_stats(const std::string& prefix, std::vector<double> errors, Metrics& m);

}  // namespace wisp
