#pragma once
// The three plots of a run, as SVG documents (see svg_plot.hpp). Each renders as a small
// "no data" SVG when the run lacks what it shows, so the files always exist.
#include <string>

#include "outputs/run_evaluation.hpp"

namespace wisp {

/// Estimate (moved by the ATE alignment when there is one) vs ground truth in the x-y plane,
/// equal axis scale, landmarks (estimated, aligned likewise, and true), start marker.
std::string trajectory_svg(const RunRecord& record, const RunEvaluation& evaluation);
/// ATE translation error of each matched pose over time, with its rmse.
std::string error_svg(const RunRecord& record, const RunEvaluation& evaluation);
/// Smallest eigenvalue over time per sensor and of the estimator; log y axis when the values
/// span more than two decades (zero and negative values drawn at a floor below the smallest).
std::string eigen_svg(const RunRecord& record);

}  // namespace wisp
