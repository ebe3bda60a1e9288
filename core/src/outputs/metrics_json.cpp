#include "outputs/metrics_json.hpp"
#include "outputs/json_text.hpp"

#include <algorithm>
#include <set>
#include <vector>

#include <nlohmann/json.hpp>

namespace wisp {
namespace {

using nlohmann::json;

const char* delta_unit_text(DeltaUnit unit) {  // the spelling parse_delta_unit reads
  switch (unit) {
    case DeltaUnit::kFrames: return "f";
    case DeltaUnit::kMetres: return "m";
    case DeltaUnit::kSeconds: return "s";
    case DeltaUnit::kDegrees: return "d";
    case DeltaUnit::kRadians: return "r";
  }
  return "?";
}

// {prefix}rmse_m, ... ; all null when `present` is false, so the schema never changes.
void put_stats(json& target, const std::string& prefix, const ErrorStats& s, bool present) {
  const std::pair<const char*, double> fields[] = {{"rmse", s.rmse},     {"mean", s.mean},
                                                   {"median", s.median}, {"std", s.std},
                                                   {"min", s.min},       {"max", s.max}};
  for (const auto& [name, value] : fields)
    target[prefix + name + "_m"] = present ? json(value) : json(nullptr);
}

void put_ate(json& doc, const RunRecord& record, const RunEvaluation& e) {
  put_stats(doc, "ate_", e.ate.stats, e.has_ate);
  doc["ate_alignment"] = to_string(record.ate_options.alignment);
  doc["ate_scale"] = e.has_ate ? json(e.ate.alignment.scale) : json(nullptr);
  doc["matched_poses"] = e.has_ate ? e.ate.stats.count : 0;
  // The mean error of the earlier and the later half of the matched poses in time: a filter
  // that learns as it goes (a survey-free map) is judged on the second.
  double first = 0, second = 0;
  const size_t n = e.ate.errors.size(), half = n / 2;
  std::vector<size_t> order(n);
  for (size_t i = 0; i < n; ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return e.ate.times[a] < e.ate.times[b]; });
  for (size_t k = 0; k < n; ++k) (k < half ? first : second) += e.ate.errors[order[k]];
  const bool halves = e.has_ate && half > 0;
  doc["ate_first_half_mean_m"] = halves ? json(first / double(half)) : json(nullptr);
  doc["ate_second_half_mean_m"] = halves ? json(second / double(n - half)) : json(nullptr);
  if (!e.has_ate) doc["ate_note"] = e.ate_note;
}

json rpe_json(const RunRecord& record, const RunEvaluation& e) {
  json rpe;
  rpe["delta"] = record.rpe_options.delta;
  rpe["unit"] = delta_unit_text(record.rpe_options.unit);
  rpe["alignment"] = to_string(record.rpe_options.alignment);
  rpe["pairs"] = e.has_rpe ? e.rpe.stats.count : 0;
  put_stats(rpe, "", e.rpe.stats, e.has_rpe && e.rpe.stats.count > 0);
  if (!e.has_rpe) rpe["note"] = e.rpe_note;
  return rpe;
}

json nullable(double value, bool present) { return present ? json(value) : json(nullptr); }

json landmarks_json(const RunRecord& record, const RunEvaluation& e) {
  const bool truth = e.landmarks_with_truth > 0;
  const ErrorStats& s = e.landmark_errors;
  return {{"count", record.landmarks.size()},
          {"groundtruth_count", record.groundtruth_landmarks.size()},
          {"with_groundtruth", e.landmarks_with_truth},
          {"position_rmse_m", nullable(s.rmse, truth)},
          {"position_mean_m", nullable(s.mean, truth)},
          {"position_median_m", nullable(s.median, truth)},
          {"position_max_m", nullable(s.max, truth)},
          {"aligned_position_rmse_m",
           nullable(e.landmark_aligned_errors.rmse, e.landmark_aligned_errors.count > 0)}};
}

// The plugin's own metrics first, then the runtime's keys over them.
json with_plugin_metrics(const RunRecord& record, const std::string& instance, json runtime) {
  json merged = json::object();
  const auto found = record.plugin_metrics.find(instance);
  if (found != record.plugin_metrics.end())
    for (const auto& [name, value] : found->second) merged[name] = value;
  for (auto& [key, value] : runtime.items()) merged[key] = value;
  return merged;
}

json sensors_json(const RunRecord& record, const RunEvaluation& e) {
  json sensors = json::object();
  for (const auto& [instance, s] : e.sensors) {
    const bool any = s.health.count > 0;
    json health = {{"count", s.health.count},
                   {"min", nullable(s.health.min, any)},
                   {"median", nullable(s.health.median, any)}};
    sensors[instance] = with_plugin_metrics(
        record, instance,
        {{"samples", s.samples}, {"measurements", s.measurements}, {"health", health}});
  }
  return sensors;
}

void put_plugins(json& doc, const RunRecord& record, const RunEvaluation& e) {
  std::set<std::string> placed;
  for (const auto& entry : e.sensors) placed.insert(entry.first);
  doc["estimator"] = json::object();
  doc["sources"] = json::object();
  doc["codecs"] = json::object();
  for (const PluginInstanceInfo& p : record.plugins) {
    if (p.kind == PluginKind::kEstimator && doc["estimator"].empty()) {
      doc["estimator"] =
          with_plugin_metrics(record, p.instance, {{"instance", p.instance}, {"type", p.type}});
    } else if (p.kind == PluginKind::kSource) {
      doc["sources"][p.instance] = with_plugin_metrics(record, p.instance, json::object());
    } else if (p.kind == PluginKind::kCodec) {
      doc["codecs"][p.instance] = with_plugin_metrics(record, p.instance, json::object());
    } else {
      continue;
    }
    placed.insert(p.instance);
  }
  // Metrics of instances nothing above placed (a second estimator, an unlisted instance) are
  // kept rather than dropped.
  doc["other"] = json::object();
  for (const auto& entry : record.plugin_metrics)
    if (!placed.count(entry.first))
      doc["other"][entry.first] = with_plugin_metrics(record, entry.first, json::object());
}

void put_timing(json& doc, const RunRecord& record, const RunEvaluation& e) {
  const bool any = e.timing.step_ms.count > 0;
  doc["runtime_s"] = record.runtime_s;
  doc["per_step_ms"] = {{"median", nullable(e.timing.step_ms.median, any)},
                        {"p90", nullable(e.timing.p90_ms, any)},
                        {"max", nullable(e.timing.step_ms.max, any)},
                        {"mean", nullable(e.timing.step_ms.mean, any)}};
}

}  // namespace

std::string metrics_json(const RunRecord& record, const RunEvaluation& evaluation) {
  json doc;
  doc["run_name"] = record.name;
  doc["seed"] = record.seed;
  put_ate(doc, record, evaluation);
  if (record.rpe_enabled) doc["rpe"] = rpe_json(record, evaluation);
  doc["frames"] = record.estimate.size();
  doc["online_frames"] = record.online.size();
  doc["samples"] = record.samples;
  doc["frames_undecodable"] = record.frames_undecodable;
  doc["late_samples"] = record.late_samples;
  doc["landmarks"] = landmarks_json(record, evaluation);
  // The maps sensors keep themselves, by instance (e.g. wifi_rssi's APs).
  doc["sensor_landmarks"] = json::object();
  for (const auto& [instance, map] : evaluation.sensor_landmarks) {
    const bool truth = map.with_truth > 0;
    doc["sensor_landmarks"][instance] = {
        {"count", map.landmarks.size()},
        {"with_groundtruth", map.with_truth},
        {"position_rmse_m", nullable(map.errors.rmse, truth)},
        {"aligned_position_rmse_m", nullable(map.aligned_errors.rmse, map.aligned_errors.count > 0)},
        {"aligned_position_median_m",
         nullable(map.aligned_errors.median, map.aligned_errors.count > 0)}};
  }
  doc["sensors"] = sensors_json(record, evaluation);
  put_plugins(doc, record, evaluation);
  put_timing(doc, record, evaluation);
  return json_text(doc) + "\n";
}

}  // namespace wisp
