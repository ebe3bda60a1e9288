#pragma once
// The plots of a run, as SVG documents (see svg_plot.hpp). Each renders as a small
// "no data" SVG when the run lacks what it shows, so the files always exist.
#include <string>

#include "outputs/run_evaluation.hpp"

namespace wisp {

/// Which plane of the world a trajectory plot shows.
enum class PlotPlane { kXY, kXZ };

/// Estimate (moved by the ATE alignment when there is one) over the ground truth, equal axis
/// scale, the extent set by the trajectories alone: with an ATE the estimate's matched poses
/// are coloured by their error; landmarks (estimated, aligned likewise, and true) are drawn
/// where they fall inside that view; start marker.
std::string trajectory_svg(const RunRecord& record, const RunEvaluation& evaluation,
                           PlotPlane plane = PlotPlane::kXY);
/// Whether the run moves out of one horizontal plane, so a side view (x-z) says something.
bool has_vertical_motion(const RunRecord& record);
/// ATE translation error of each matched pose over time, with its rmse.
std::string error_svg(const RunRecord& record, const RunEvaluation& evaluation);
/// ATE rotation error (angle of R_ref⁻¹ R_est after alignment, degrees) over time.
std::string rotation_error_svg(const RunRecord& record, const RunEvaluation& evaluation);
/// RPE translation error of each pose pair over time (the later pose's time), with its rmse.
std::string rpe_svg(const RunRecord& record, const RunEvaluation& evaluation);
/// Smallest eigenvalue over time per sensor and of the estimator, decimated to bins of about
/// two pixels (the bin's median, and its minimum as a thin envelope); the degeneracy gate's
/// threshold as a line and the stretches the primary sensor spent below it shaded; log y axis
/// when the values span more than two decades.
std::string eigen_svg(const RunRecord& record);

}  // namespace wisp
