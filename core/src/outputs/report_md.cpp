#include "outputs/report_md.hpp"

#include <sstream>

#include "outputs/number_format.hpp"
#include "provenance.hpp"

namespace wisp {
namespace {

// Landmark tables longer than this are summarised, not listed.
constexpr size_t kMaxLandmarkRows = 50;

// A table cell: a '|' would end the cell, a line break the row.
std::string cell(const std::string& text) {
  std::string out;
  for (char c : text) {
    if (c == '|') out += "\\|";
    else if (c == '\n' || c == '\r') out += ' ';
    else out += c;
  }
  return out;
}

std::string metres(double value) { return format_fixed(value, 4); }
std::string value(double v) { return format_general(v, 4); }

void header(std::ostream& out, const RunRecord& record) {
  out << "# wisp run: " << (record.name.empty() ? "(unnamed)" : record.name) << "\n\n"
      << "| | |\n|---|---|\n"
      << "| config | `" << cell(record.config_path) << "` |\n"
      << "| config sha256 | `" << sha256_hex(record.config_yaml) << "` |\n"
      << "| overrides | ";
  if (record.overrides.empty()) out << "none";
  for (size_t i = 0; i < record.overrides.size(); ++i)
    out << (i ? ", " : "") << "`" << cell(record.overrides[i]) << "`";
  out << " |\n"
      << "| seed | " << record.seed << " |\n"
      << "| wisp | " << WISP_VERSION_STRING << " (commit " << wisp_git_commit() << ") |\n\n";
}

void plugins(std::ostream& out, const RunRecord& record) {
  out << "## Plugins\n\n";
  if (record.plugins.empty()) {
    out << "No plugins recorded.\n\n";
    return;
  }
  out << "| instance | type | version | kind |\n|---|---|---|---|\n";
  for (const PluginInstanceInfo& p : record.plugins)
    out << "| " << cell(p.instance) << " | " << cell(p.type) << " | " << cell(p.version) << " | "
        << to_string(p.kind) << " |\n";
  out << "\n";
}

void stats_table(std::ostream& out, const ErrorStats& s) {
  out << "| rmse [m] | mean [m] | median [m] | std [m] | min [m] | max [m] |\n"
      << "|---|---|---|---|---|---|\n"
      << "| " << metres(s.rmse) << " | " << metres(s.mean) << " | " << metres(s.median) << " | "
      << metres(s.std) << " | " << metres(s.min) << " | " << metres(s.max) << " |\n\n";
}

void trajectory(std::ostream& out, const RunRecord& record, const RunEvaluation& e) {
  out << "## Trajectory\n\n"
      << record.estimate.size() << " estimated poses (" << record.online.size()
      << " online), " << record.samples << " samples, " << record.groundtruth.size()
      << " ground-truth poses.\n\n";
  if (record.frames_undecodable > 0)
    out << record.frames_undecodable
        << " frames of live sources could not be decoded and were dropped.\n\n";
  out << "### Absolute trajectory error\n\n";
  if (!e.has_ate) {
    out << "Not computed: " << e.ate_note << ".\n\n";
    return;
  }
  out << "Alignment " << to_string(record.ate_options.alignment);
  if (record.ate_options.alignment == Alignment::kSim3)
    out << " (scale " << value(e.ate.alignment.scale) << ")";
  out << ", " << e.ate.stats.count << " of " << record.estimate.size() << " poses matched.\n\n";
  stats_table(out, e.ate.stats);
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

void rpe(std::ostream& out, const RunRecord& record, const RunEvaluation& e) {
  if (!record.rpe_enabled) return;
  out << "### Relative pose error\n\n";
  if (!e.has_rpe) {
    out << "Not computed: " << e.rpe_note << ".\n\n";
    return;
  }
  out << "Delta " << value(record.rpe_options.delta) << " " << unit_name(record.rpe_options.unit)
      << ", alignment " << to_string(record.rpe_options.alignment) << ", " << e.rpe.stats.count
      << " pairs.\n\n";
  stats_table(out, e.rpe.stats);
}

void sensors(std::ostream& out, const RunEvaluation& e) {
  out << "## Sensors\n\n";
  if (e.sensors.empty()) {
    out << "No sensors recorded.\n\n";
    return;
  }
  out << "| sensor | samples | measurements | health reports | min eigenvalue: min | median |\n"
      << "|---|---|---|---|---|---|\n";
  for (const auto& [instance, s] : e.sensors) {
    const bool any = s.health.count > 0;
    out << "| " << cell(instance) << " | " << s.samples << " | " << s.measurements << " | "
        << s.health.count << " | " << (any ? value(s.health.min) : "-") << " | "
        << (any ? value(s.health.median) : "-") << " |\n";
  }
  out << "\n";
}

void landmark_rows(std::ostream& out, const RunEvaluation& e) {
  out << "| id | x [m] | y [m] | z [m] | observations | error [m] |\n"
      << "|---|---|---|---|---|---|\n";
  for (const LandmarkComparison& row : e.landmarks) {
    const Eigen::Vector3d& p = row.estimate.position;
    out << "| " << cell(row.estimate.id) << " | " << metres(p.x()) << " | " << metres(p.y())
        << " | " << metres(p.z()) << " | " << row.estimate.observations << " | "
        << (row.has_truth ? metres(row.error_m) : "-") << " |\n";
  }
  out << "\n";
}

void landmarks(std::ostream& out, const RunRecord& record, const RunEvaluation& e) {
  out << "## Landmarks\n\n"
      << record.landmarks.size() << " estimated, " << record.groundtruth_landmarks.size()
      << " in the ground truth, " << e.landmarks_with_truth << " matched by id.\n\n";
  if (e.landmarks_with_truth > 0) {
    out << "Position error (estimator frame):\n\n";
    stats_table(out, e.landmark_errors);
    if (e.landmark_aligned_errors.count > 0)
      out << "After the ATE alignment: rmse " << metres(e.landmark_aligned_errors.rmse)
          << " m.\n\n";
  }
  if (!e.landmarks.empty() && e.landmarks.size() <= kMaxLandmarkRows) landmark_rows(out, e);
}

void plots(std::ostream& out, const RunRecord& record) {
  if (!record.plots) return;
  out << "## Plots\n\n"
      << "- [trajectory](trajectory.svg): estimate vs ground truth, x-y plane\n"
      << "- [error](error.svg): absolute trajectory error over time\n"
      << "- [eigen](eigen.svg): smallest eigenvalue per sensor and of the estimator\n\n"
      << "![trajectory](trajectory.svg)\n\n";
}

// The one non-deterministic section: wall times. Kept last so a diff of two reports of the
// same run shows only this tail.
void timing(std::ostream& out, const RunRecord& record, const RunEvaluation& e) {
  out << "## Timing\n\n"
      << "Wall time, varies from run to run.\n\n"
      << "| runtime [s] | steps | median [ms] | p90 [ms] | max [ms] | mean [ms] |\n"
      << "|---|---|---|---|---|---|\n";
  const ErrorStats& s = e.timing.step_ms;
  out << "| " << format_fixed(record.runtime_s, 3) << " | " << s.count << " | "
      << format_fixed(s.median, 3) << " | " << format_fixed(e.timing.p90_ms, 3) << " | "
      << format_fixed(s.max, 3) << " | " << format_fixed(s.mean, 3) << " |\n";
}

}  // namespace

std::string report_markdown(const RunRecord& record, const RunEvaluation& evaluation) {
  std::ostringstream out;
  header(out, record);
  plugins(out, record);
  trajectory(out, record, evaluation);
  rpe(out, record, evaluation);
  sensors(out, evaluation);
  landmarks(out, record, evaluation);
  plots(out, record);
  timing(out, record, evaluation);
  return out.str();
}

}  // namespace wisp
