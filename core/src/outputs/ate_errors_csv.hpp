#pragma once
// ate_errors.csv: the per-pose translation error of a run's ATE, with the matched reference
// position and the aligned estimate beside it, at full precision. What a user plots error over
// time or an error CDF from, and what `wisp compare` reads back from each run's folder.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "wisp/evaluation.hpp"

namespace wisp {

/// The file's contents for an ATE: a header line, then one row a matched pose
/// (time_s, error_m, ref_x_m, ref_y_m, ref_z_m, est_x_m, est_y_m, est_z_m).
std::string ate_errors_csv(const AteResult& ate);

/// The rows of an ate_errors.csv, column by column.
struct AteErrorSeries {
  std::vector<double> times;
  std::vector<double> errors;
  std::vector<Eigen::Vector3d> reference;
  std::vector<Eigen::Vector3d> aligned_estimate;
};

/// Reads a file written by ate_errors_csv(); a DataError names file:line and column otherwise.
AteErrorSeries read_ate_errors_csv(const std::string& path);

}  // namespace wisp
