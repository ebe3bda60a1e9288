#include "outputs/report_md.hpp"

#include <sstream>

#include "outputs/aps_csv.hpp"
#include "outputs/number_format.hpp"
#include "provenance.hpp"

namespace wisp {
namespace {

// Landmark tables longer than this are summarised, not listed.
constexpr size_t kMaxLandmarkRows = 50;

using Rows = std::vector<std::vector<std::string>>;

std::string metres(double value) { return format_fixed(value, 4); }
std::string value(double v) { return format_general(v, 4); }
std::string count(size_t n) { return std::to_string(n); }

void header(ReportDocument& doc, const RunRecord& record) {
  std::string overrides = record.overrides.empty() ? "none" : "";
  for (size_t i = 0; i < record.overrides.size(); ++i)
    overrides += (i ? ", `" : "`") + record.overrides[i] + "`";
  doc.table({"", ""}, {{"config", "`" + record.config_path + "`"},
                       {"config sha256", "`" + sha256_hex(record.config_yaml) + "`"},
                       {"overrides", overrides},
                       {"seed", std::to_string(record.seed)},
                       {"wisp", std::string(WISP_VERSION_STRING) + " (commit " +
                                    wisp_git_commit() + ")"}});
}

// The outcome in one paragraph, before the details.
void summary(ReportDocument& doc, const RunRecord& record, const RunEvaluation& e) {
  std::ostringstream s;
  s << "**Summary.** " << record.estimate.size() << " poses estimated from " << record.samples
    << " samples";
  if (e.has_ate)
    s << "; ATE rmse **" << metres(e.ate.stats.rmse) << " m** (max " << metres(e.ate.stats.max)
      << " m) over " << e.ate.stats.count << " matched poses, alignment "
      << to_string(record.ate_options.alignment);
  else
    s << "; no ATE (" << e.ate_note << ")";
  if (e.has_rpe) s << "; RPE rmse " << metres(e.rpe.stats.rmse) << " m";
  s << "; " << record.landmarks.size() << " landmarks in the estimator";
  if (e.landmark_aligned_errors.count > 0)
    s << " (" << metres(e.landmark_aligned_errors.rmse) << " m rmse after the alignment)";
  for (const auto& [instance, rows] : e.sensor_landmarks) {
    s << ", " << rows.landmarks.size() << " mapped by " << instance;
    if (rows.aligned_errors.count > 0)
      s << " (" << metres(rows.aligned_errors.rmse) << " m rmse after the alignment)";
  }
  s << ".";
  doc.paragraph(s.str());
}

void plugins(ReportDocument& doc, const RunRecord& record) {
  doc.heading(2, "Plugins");
  if (record.plugins.empty()) {
    doc.paragraph("No plugins recorded.");
    return;
  }
  Rows rows;
  for (const PluginInstanceInfo& p : record.plugins)
    rows.push_back({p.instance, p.type, p.version, to_string(p.kind)});
  doc.table({"instance", "type", "version", "kind"}, rows);
}

void stats_table(ReportDocument& doc, const ErrorStats& s) {
  doc.table({"rmse [m]", "mean [m]", "median [m]", "std [m]", "min [m]", "max [m]"},
            {{metres(s.rmse), metres(s.mean), metres(s.median), metres(s.std), metres(s.min),
              metres(s.max)}});
}

void trajectory(ReportDocument& doc, const RunRecord& record, const RunEvaluation& e) {
  doc.heading(2, "Trajectory");
  doc.paragraph(count(record.estimate.size()) + " estimated poses (" + count(record.online.size()) +
                " online), " + count(record.samples) + " samples, " +
                count(record.groundtruth.size()) + " ground-truth poses.");
  if (record.frames_undecodable > 0)
    doc.paragraph(count(record.frames_undecodable) +
                  " frames of live sources could not be decoded and were dropped.");
  doc.heading(3, "Absolute trajectory error");
  if (!e.has_ate) {
    doc.paragraph("Not computed: " + e.ate_note + ".");
    return;
  }
  std::string how = std::string("Alignment ") + to_string(record.ate_options.alignment);
  if (record.ate_options.alignment == Alignment::kSim3)
    how += " (scale " + value(e.ate.alignment.scale) + ")";
  doc.paragraph(how + ", " + count(e.ate.stats.count) + " of " + count(record.estimate.size()) +
                " poses matched.");
  stats_table(doc, e.ate.stats);
}

const char* unit_name(DeltaUnit unit) {
  switch (unit) {
    case DeltaUnit::kFrames: return "frames";
    case DeltaUnit::kMetres: return "m";
    case DeltaUnit::kSeconds: return "s";
    case DeltaUnit::kDegrees: return "deg";
    case DeltaUnit::kRadians: return "rad";
  }
  return "?";
}

void rpe(ReportDocument& doc, const RunRecord& record, const RunEvaluation& e) {
  if (!record.rpe_enabled) return;
  doc.heading(3, "Relative pose error");
  if (!e.has_rpe) {
    doc.paragraph("Not computed: " + e.rpe_note + ".");
    return;
  }
  doc.paragraph("Delta " + value(record.rpe_options.delta) + " " +
                unit_name(record.rpe_options.unit) + ", alignment " + std::string(
                to_string(record.rpe_options.alignment)) + ", " + count(e.rpe.stats.count) +
                " pairs.");
  stats_table(doc, e.rpe.stats);
}

void sensors(ReportDocument& doc, const RunRecord& record, const RunEvaluation& e) {
  doc.heading(2, "Sensors");
  if (e.sensors.empty()) {
    doc.paragraph("No sensors recorded.");
  } else {
    Rows rows;
    for (const auto& [instance, s] : e.sensors) {
      const bool any = s.health.count > 0;
      rows.push_back({instance, count(s.samples), count(s.measurements), count(s.health.count),
                      any ? value(s.health.min) : "-", any ? value(s.health.median) : "-"});
    }
    doc.table({"sensor", "samples", "measurements", "health reports", "min eigenvalue: min",
               "median"},
              rows);
  }
  if (std::isfinite(record.fusion_threshold))
    doc.paragraph("Fusion: `degeneracy`, the fallback sensors' fixes pass while " +
                  record.fusion_primary + "'s smallest eigenvalue is below " +
                  value(record.fusion_threshold) + ".");
  // What each plugin counted (loops verified and rejected, lost frames, fixes let through...):
  // everything the run knows, not only what the tables above summarise.
  doc.heading(3, "What each plugin reports");
  bool any = false;
  for (const auto& [instance, metrics] : record.plugin_metrics) {
    if (metrics.empty()) continue;
    any = true;
    Rows rows;
    for (const auto& [key, v] : metrics) rows.push_back({key, value(v)});
    doc.paragraph("**" + instance + "**");
    doc.table({"metric", "value"}, rows);
  }
  if (!any) doc.paragraph("No plugin reported metrics.");
}

void landmark_table(ReportDocument& doc, const std::vector<LandmarkComparison>& landmarks) {
  Rows rows;
  for (const LandmarkComparison& row : landmarks) {
    const Eigen::Vector3d& p = row.estimate.position;
    rows.push_back({row.estimate.id, metres(p.x()), metres(p.y()), metres(p.z()),
                    std::to_string(row.estimate.observations),
                    row.has_truth ? metres(row.error_m) : "-",
                    std::isfinite(row.aligned_error_m) ? metres(row.aligned_error_m) : "-"});
  }
  doc.table({"id", "x [m]", "y [m]", "z [m]", "observations", "error [m]",
             "error after alignment [m]"},
            rows);
}

void landmark_errors(ReportDocument& doc, const ErrorStats& raw, const ErrorStats& aligned) {
  if (aligned.count > 0) {
    doc.paragraph("Position error after the ATE alignment (the frame the trajectory is scored "
                  "in):");
    stats_table(doc, aligned);
  }
  if (raw.count > 0) {
    doc.paragraph("In the estimator's own frame:");
    stats_table(doc, raw);
  }
}

void landmarks(ReportDocument& doc, const RunRecord& record, const RunEvaluation& e) {
  doc.heading(2, "Landmarks");
  doc.paragraph(count(record.landmarks.size()) + " estimated by the estimator (`aps.csv`), " +
                count(record.groundtruth_landmarks.size()) + " in the ground truth, " +
                count(e.landmarks_with_truth) + " matched by id.");
  if (e.landmarks_with_truth > 0) landmark_errors(doc, e.landmark_errors, e.landmark_aligned_errors);
  if (!e.landmarks.empty() && e.landmarks.size() <= kMaxLandmarkRows) landmark_table(doc, e.landmarks);
  for (const auto& [instance, map] : e.sensor_landmarks) {
    doc.heading(3, "Mapped by " + instance);
    doc.paragraph(count(map.landmarks.size()) + " landmarks in " + instance + "'s own map (`" +
                  sensor_landmarks_file(instance) + "`), " + count(map.with_truth) +
                  " matched to the ground truth by id.");
    if (map.with_truth > 0) landmark_errors(doc, map.errors, map.aligned_errors);
    if (!map.landmarks.empty() && map.landmarks.size() <= kMaxLandmarkRows)
      landmark_table(doc, map.landmarks);
  }
}

void plot_section(ReportDocument& doc, const std::vector<RunPlot>& plots) {
  if (plots.empty()) return;
  doc.heading(2, "Plots");
  std::vector<std::string> items;
  for (const RunPlot& p : plots) items.push_back("[" + p.file + "](" + p.file + "): " + p.caption);
  doc.list(items);
  for (const RunPlot& p : plots) doc.plot(p.file, p.caption);
}

// The one non-deterministic section: wall times. Kept last so a diff of two reports of the
// same run shows only this tail.
void timing(ReportDocument& doc, const RunRecord& record, const RunEvaluation& e) {
  doc.heading(2, "Timing");
  doc.paragraph("Wall time, varies from run to run.");
  const ErrorStats& s = e.timing.step_ms;
  doc.table({"runtime [s]", "steps", "median [ms]", "p90 [ms]", "max [ms]", "mean [ms]"},
            {{format_fixed(record.runtime_s, 3), count(s.count), format_fixed(s.median, 3),
              format_fixed(e.timing.p90_ms, 3), format_fixed(s.max, 3), format_fixed(s.mean, 3)}});
}

}  // namespace

ReportDocument run_report(const RunRecord& record, const RunEvaluation& evaluation,
                          const std::vector<RunPlot>& plots) {
  ReportDocument doc("wisp run: " + (record.name.empty() ? std::string("(unnamed)") : record.name));
  header(doc, record);
  summary(doc, record, evaluation);
  plugins(doc, record);
  trajectory(doc, record, evaluation);
  rpe(doc, record, evaluation);
  sensors(doc, record, evaluation);
  landmarks(doc, record, evaluation);
  plot_section(doc, plots);
  timing(doc, record, evaluation);
  return doc;
}

std::string report_markdown(const RunRecord& record, const RunEvaluation& evaluation,
                            const std::vector<RunPlot>& plots) {
  return render_markdown(run_report(record, evaluation, plots));
}

}  // namespace wisp
