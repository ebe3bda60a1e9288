#pragma once
// What a comparison's report is made of, read back from the runs' output folders: the grid's
// spec (compare_spec.json, written before any run starts) and each run's metrics.json and
// ate_errors.csv. Every executor (threads here, a Slurm array, a script run by hand) writes the
// same folders, so one collect step gives the same compare.json whichever ran the grid.
#include <cstdint>
#include <limits>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "compare/compare.hpp"

namespace wisp {

/// The figures a comparison tabulates for one run, from its metrics.json (NaN where absent).
struct CompareFigures {
  double rmse = std::numeric_limits<double>::quiet_NaN();
  double median = std::numeric_limits<double>::quiet_NaN();
  double std = std::numeric_limits<double>::quiet_NaN();
  double min = std::numeric_limits<double>::quiet_NaN();
  double max = std::numeric_limits<double>::quiet_NaN();
  double landmark_rmse = std::numeric_limits<double>::quiet_NaN();  ///< after alignment
  double step_ms = std::numeric_limits<double>::quiet_NaN();        ///< wall clock
  double runtime_s = std::numeric_limits<double>::quiet_NaN();      ///< wall clock
};

/// One cell of the grid as found on disk.
struct CompareRunResult {
  CompareTask task;
  bool complete = false;  ///< metrics.json present, readable and of this run's seed
  std::string missing;    ///< why not complete ("no metrics.json", a parse error, ...)
  std::string log;        ///< the task's log file where an executor keeps one and it exists
  CompareFigures figures;
  // The ATE series (empty without ground truth), for the overlaid plots.
  std::vector<double> times;
  std::vector<double> errors;
  std::vector<Eigen::Vector3d> reference;
  std::vector<Eigen::Vector3d> aligned_estimate;
};

/// Writes `<output_dir>/compare_spec.json`: everything --collect needs to find and label the runs.
void write_compare_spec(const CompareSpec& spec);
/// Reads `<dir>/compare_spec.json`; the spec's output_dir becomes `dir`. A missing or malformed
/// file is a DataError naming it (and saying that --collect takes a compare's output folder).
CompareSpec read_compare_spec(const std::string& dir);

/// The log file an executor writes for task `index` (`<output>/logs/task_<index>.log`).
std::string compare_task_log(const CompareSpec& spec, size_t index);

/// Reads every task's folder; never throws for a run that is missing or broken (the result
/// says what is wrong), only for a spec that cannot be read.
std::vector<CompareRunResult> collect_compare_runs(const CompareSpec& spec);

}  // namespace wisp
