#pragma once
// The run's report: what ran (config, seed, plugins), how well (ATE, RPE, landmarks), what each
// sensor and the estimator did (their own metrics: loops, lost frames, fixes let through), the
// plots and the timing. One document, written as report.md and as the self-contained
// report.html. Everything but the final "Timing" section is deterministic.
#include <map>
#include <string>
#include <vector>

#include "outputs/report_document.hpp"
#include "outputs/run_evaluation.hpp"

namespace wisp {

/// A plot of the run: its file name beside the report and what it shows.
struct RunPlot {
  std::string file;
  std::string caption;
};

/// The report's content; `plots` are the files written for this run (none when plots are off).
ReportDocument run_report(const RunRecord& record, const RunEvaluation& evaluation,
                          const std::vector<RunPlot>& plots);

/// report.md of run_report() (the plots linked).
std::string report_markdown(const RunRecord& record, const RunEvaluation& evaluation,
                            const std::vector<RunPlot>& plots = {});

}  // namespace wisp
