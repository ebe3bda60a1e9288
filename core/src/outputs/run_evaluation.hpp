#pragma once
// Everything the output writers derive from a RunRecord, computed once so that metrics.json,
// report.md and the plots always show the same numbers: ATE/RPE against the ground truth,
// landmark errors, per-sensor health statistics and step timing.
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "run_record.hpp"
#include "wisp/evaluation.hpp"

namespace wisp {

/// One estimated landmark next to its ground truth (matched by id), if any.
struct LandmarkComparison {
  LandmarkEstimate estimate;
  bool has_truth = false;
  Eigen::Vector3d truth = Eigen::Vector3d::Zero();
  /// |estimate − truth| in the estimator's frame (what aps.csv reports); NaN without truth.
  double error_m = std::numeric_limits<double>::quiet_NaN();
  /// The same after moving the estimate by the ATE alignment; NaN without truth or ATE.
  double aligned_error_m = std::numeric_limits<double>::quiet_NaN();
  /// The estimate moved by the ATE alignment (the position itself when there is no ATE).
  Eigen::Vector3d aligned_position = Eigen::Vector3d::Zero();
};

/// One set of estimated landmarks against the ground truth.
struct LandmarkSetEvaluation {
  std::vector<LandmarkComparison> landmarks;  ///< sorted by id
  size_t with_truth = 0;
  ErrorStats errors;          ///< over LandmarkComparison::error_m
  ErrorStats aligned_errors;  ///< over LandmarkComparison::aligned_error_m
};

struct SensorSummary {
  size_t samples = 0;       ///< samples the sensor processed
  size_t measurements = 0;  ///< measurements it produced
  ErrorStats health;        ///< statistics of its finite min_eigenvalue reports
};

/// Wall-time statistics of the run's steps (vary from run to run, unlike everything else).
struct StepTiming {
  ErrorStats step_ms;  ///< count, mean, median, max... of RunRecord::step_ms
  double p90_ms = 0;   ///< 90th percentile, linear interpolation between order statistics
};

struct RunEvaluation {
  bool has_ate = false;
  AteResult ate;
  std::string ate_note;  ///< why there is no ATE, when has_ate is false
  bool has_rpe = false;
  RpeResult rpe;
  std::string rpe_note;  ///< why there is no RPE, when it was enabled but has_rpe is false

  std::vector<LandmarkComparison> landmarks;  ///< sorted by id
  size_t landmarks_with_truth = 0;
  ErrorStats landmark_errors;          ///< over LandmarkComparison::error_m
  ErrorStats landmark_aligned_errors;  ///< over LandmarkComparison::aligned_error_m

  /// The maps sensors keep themselves (RunRecord::sensor_landmarks), by instance.
  std::map<std::string, LandmarkSetEvaluation> sensor_landmarks;

  std::map<std::string, SensorSummary> sensors;  ///< every sensor instance the record names
  StepTiming timing;
};

/// Evaluates a finished run. Too few matching poses for an ATE (or RPE) is not an error: the
/// result then has has_ate == false and ate_note says why.
RunEvaluation evaluate_run(const RunRecord& record);

/// Linear-interpolation percentile (q in [0, 1]) of `values`; 0 when empty.
double percentile(std::vector<double> values, double q);

}  // namespace wisp
