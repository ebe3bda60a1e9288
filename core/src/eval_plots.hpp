#pragma once
// `wisp eval --save_plot DIR`: the plots evo draws for one trajectory, as SVG files
// (trajectory.svg, the aligned estimate over the reference coloured by its error;
// ate.svg, the error over time; rpe.svg when an RPE was computed).
#include <optional>
#include <string>
#include <vector>

#include "wisp/evaluation.hpp"

namespace wisp {

/// Writes the plots into `dir` (created); returns the files written. `relation` names the
/// errors' unit. Throws wisp::Error (kExitFailure) naming a file that cannot be written.
std::vector<std::string> write_eval_plots(const std::string& dir, const Trajectory& reference,
                                          const AteResult& ate, const std::optional<RpeResult>& rpe,
                                          PoseRelation relation, Alignment alignment);

}  // namespace wisp
