#pragma once
// report.md: a human summary of a run — what ran (config, seed, plugins), how well (ATE, RPE,
// landmarks), what the sensors did, links to the plots, and timing. Everything but the final
// "Timing" section is deterministic.
#include <string>

#include "outputs/run_evaluation.hpp"

namespace wisp {

/// The whole document. The plots are linked only when record.plots is set.
std::string report_markdown(const RunRecord& record, const RunEvaluation& evaluation);

}  // namespace wisp
