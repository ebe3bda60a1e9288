#pragma once
// Writes every output file of a finished run into one directory:
//   trajectory.tum, trajectory_online.tum (if any), groundtruth.tum (if any), aps.csv,
//   metrics.json, report.md, provenance.json, and trajectory.svg, error.svg, eigen.svg
//   (unless record.plots is false).
// The folder is written whole (outputs/output_folder.hpp): it appears, or replaces the
// previous run, only once every file is there. All of them are
// byte-identical for the same record, except the wall-time fields `runtime_s` and
// `per_step_ms` of metrics.json and the "Timing" section of report.md.
#include <string>
#include <vector>

#include "outputs/run_evaluation.hpp"
#include "run_record.hpp"

namespace wisp {

/// What the writers computed (has_ate, ate, rpe, landmark errors...) and where they wrote it,
/// so the caller can print a one-line summary without reading the files back.
struct OutputSummary : RunEvaluation {
  std::vector<std::string> files;  ///< paths written, in writing order
};

/// Creates `dir` (and its parents) and writes the files above. Throws wisp::Error
/// (kExitFailure) naming the file or directory that could not be written.
OutputSummary write_outputs(const RunRecord& record, const std::string& dir);

}  // namespace wisp
