#pragma once
// aps.csv: the landmark (access point) map, one row per landmark sorted by id:
//   id,x,y,z,p0_dbm,eta,sigma_db,cov_xx,cov_xy,cov_yy,observations
// plus gt_x,gt_y,gt_z,error_m when the run has ground-truth landmarks (NaN for a landmark
// without a truth of the same id). Positions are in the estimator's frame; NaN is "nan".
#include <string>

#include "outputs/run_evaluation.hpp"

namespace wisp {

/// The whole file: a header line, then one line per landmark (header only when there are none).
std::string aps_csv(const RunRecord& record, const RunEvaluation& evaluation);
/// The same layout for one set of landmarks (a sensor's own map).
std::string aps_csv(const RunRecord& record, const std::vector<LandmarkComparison>& landmarks);
/// The file a sensor's own map is written to: landmarks_<instance>.csv (characters other
/// than letters, digits, '.', '_' and '-' become '_').
std::string sensor_landmarks_file(const std::string& instance);

}  // namespace wisp
