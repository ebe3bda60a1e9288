#include "outputs/run_evaluation.hpp"

#include <algorithm>
#include <cmath>

#include "wisp/error.hpp"

namespace wisp {
namespace {

void evaluate_ate(const RunRecord& record, RunEvaluation& result) {
  if (record.groundtruth.empty()) {
    result.ate_note = "no ground truth";
    return;
  }
  if (record.estimate.empty()) {
    result.ate_note = "empty estimate";
    return;
  }
  try {
    result.ate = compute_ate(record.groundtruth, record.estimate, record.ate_options);
    result.has_ate = true;
  } catch (const DataError& e) {
    result.ate_note = e.what();
  }
}

void evaluate_rpe(const RunRecord& record, RunEvaluation& result) {
  if (!record.rpe_enabled) return;
  if (record.groundtruth.empty() || record.estimate.empty()) {
    result.rpe_note = record.groundtruth.empty() ? "no ground truth" : "empty estimate";
    return;
  }
  try {
    result.rpe = compute_rpe(record.groundtruth, record.estimate, record.rpe_options);
    result.has_rpe = true;
  } catch (const DataError& e) {
    result.rpe_note = e.what();
  }
}

std::vector<LandmarkComparison> compare_landmarks(const RunRecord& record,
                                                  const std::vector<LandmarkEstimate>& estimates,
                                                  const RunEvaluation& r) {
  std::map<std::string, Eigen::Vector3d> truth;
  for (const LandmarkEstimate& t : record.groundtruth_landmarks) truth.emplace(t.id, t.position);
  std::vector<LandmarkComparison> rows;
  for (const LandmarkEstimate& e : estimates) {
    LandmarkComparison row;
    row.estimate = e;
    row.aligned_position =
        r.has_ate ? r.ate.alignment.apply(Pose3(e.position, Eigen::Quaterniond::Identity())).t
                  : e.position;
    const auto found = truth.find(e.id);
    if (found != truth.end()) {
      row.has_truth = true;
      row.truth = found->second;
      row.error_m = (e.position - row.truth).norm();
      if (r.has_ate) row.aligned_error_m = (row.aligned_position - row.truth).norm();
    }
    rows.push_back(row);
  }
  // Stable, so duplicate ids keep the estimator's order: the output stays deterministic.
  std::stable_sort(rows.begin(), rows.end(), [](const auto& a, const auto& b) {
    return a.estimate.id < b.estimate.id;
  });
  return rows;
}

LandmarkSetEvaluation evaluate_landmarks(const RunRecord& record,
                                         const std::vector<LandmarkEstimate>& estimates,
                                         const RunEvaluation& result) {
  LandmarkSetEvaluation set;
  set.landmarks = compare_landmarks(record, estimates, result);
  std::vector<double> errors, aligned;
  for (const LandmarkComparison& row : set.landmarks) {
    if (!row.has_truth) continue;
    errors.push_back(row.error_m);
    if (std::isfinite(row.aligned_error_m)) aligned.push_back(row.aligned_error_m);
  }
  set.with_truth = errors.size();
  if (!errors.empty()) set.errors = error_stats(errors);
  if (!aligned.empty()) set.aligned_errors = error_stats(aligned);
  return set;
}

void summarise_landmarks(const RunRecord& record, RunEvaluation& result) {
  LandmarkSetEvaluation own = evaluate_landmarks(record, record.landmarks, result);
  result.landmarks = std::move(own.landmarks);
  result.landmarks_with_truth = own.with_truth;
  result.landmark_errors = own.errors;
  result.landmark_aligned_errors = own.aligned_errors;
  for (const auto& [instance, estimates] : record.sensor_landmarks)
    result.sensor_landmarks[instance] = evaluate_landmarks(record, estimates, result);
}

// Every sensor the record mentions: by kind, by counts or by health reports.
void summarise_sensors(const RunRecord& record, RunEvaluation& result) {
  for (const PluginInstanceInfo& p : record.plugins)
    if (p.kind == PluginKind::kSensor) result.sensors[p.instance];
  for (const auto& [instance, counts] : record.sensor_counts) {
    result.sensors[instance].samples = counts.first;
    result.sensors[instance].measurements = counts.second;
  }
  for (const auto& [instance, reports] : record.health) {
    std::vector<double> values;
    for (const HealthReport& h : reports)
      if (std::isfinite(h.min_eigenvalue)) values.push_back(h.min_eigenvalue);
    if (!values.empty()) result.sensors[instance].health = error_stats(values);
  }
}

}  // namespace

double percentile(std::vector<double> values, double q) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const double position = std::clamp(q, 0.0, 1.0) * static_cast<double>(values.size() - 1);
  const size_t below = static_cast<size_t>(std::floor(position));
  const size_t above = std::min(below + 1, values.size() - 1);
  const double weight = position - static_cast<double>(below);
  return values[below] + weight * (values[above] - values[below]);
}

RunEvaluation evaluate_run(const RunRecord& record) {
  RunEvaluation result;
  evaluate_ate(record, result);
  evaluate_rpe(record, result);
  summarise_landmarks(record, result);
  summarise_sensors(record, result);
  if (!record.step_ms.empty()) {
    result.timing.step_ms = error_stats(record.step_ms);
    result.timing.p90_ms = percentile(record.step_ms, 0.9);
  }
  return result;
}

}  // namespace wisp
