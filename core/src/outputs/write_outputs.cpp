#include "outputs/write_outputs.hpp"

#include <filesystem>
#include <map>
#include <sstream>
#include <system_error>

#include "outputs/aps_csv.hpp"
#include "outputs/ate_errors_csv.hpp"
#include "outputs/atomic_file.hpp"
#include "outputs/metrics_json.hpp"
#include "outputs/number_format.hpp"
#include "outputs/output_folder.hpp"
#include "outputs/report_md.hpp"
#include "outputs/run_plots.hpp"
#include "provenance.hpp"
#include "wisp/error.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;

// Writes one file into the output directory and records it in the summary.
class OutputDirectory {
 public:
  OutputDirectory(const std::string& dir, OutputSummary& summary) : dir_(dir), summary_(summary) {}

  void text(const std::string& name, const std::string& content) {
    const std::string path = path_of(name);
    write_file_atomically(path, content);
    summary_.files.push_back(path);
  }
  void trajectory(const std::string& name, const Trajectory& trajectory) {
    trajectory_as(name, trajectory, &write_tum);
  }
  void trajectory_as(const std::string& name, const Trajectory& trajectory,
                     void (*write)(const Trajectory&, const std::string&)) {
    const std::string path = path_of(name);
    write_atomically_with(path, [&](const std::string& temporary) { write(trajectory, temporary); });
    summary_.files.push_back(path);
  }

 private:
  std::string path_of(const std::string& name) const { return (fs::path(dir_) / name).string(); }

  std::string dir_;
  OutputSummary& summary_;
};

}  // namespace

OutputSummary write_outputs(const RunRecord& record, const std::string& dir) {
  OutputFolder folder(dir);
  OutputSummary summary;
  static_cast<RunEvaluation&>(summary) = evaluate_run(record);
  OutputDirectory out(folder.staging(), summary);

  out.trajectory("trajectory.tum", record.estimate);
  if (!record.online.empty()) out.trajectory("trajectory_online.tum", record.online);
  if (!record.groundtruth.empty()) out.trajectory("groundtruth.tum", record.groundtruth);
  if (summary.has_ate) {
    out.trajectory("trajectory_aligned.tum", summary.ate.aligned_estimate);
    out.text("ate_errors.csv", ate_errors_csv(summary.ate));
  }
  for (const std::string& format : record.trajectory_formats) {
    if (format == "euroc") {
      out.trajectory_as("trajectory_euroc.csv", record.estimate, &write_euroc);
      if (!record.groundtruth.empty())
        out.trajectory_as("groundtruth_euroc.csv", record.groundtruth, &write_euroc);
    } else if (format == "kitti" && summary.has_ate) {
      // KITTI pairs pose i with pose i: the estimate's matched poses (as estimated, before the
      // alignment) beside the truth they matched.
      Trajectory matched;
      std::ostringstream times;
      for (double t : summary.ate.times) {
        matched.push_back(*nearest_in_time(record.estimate, t));
        times << format_general(t, 17) << "\n";
      }
      out.trajectory_as("trajectory.kitti", matched, &write_kitti);
      out.trajectory_as("groundtruth.kitti", summary.ate.reference, &write_kitti);
      out.text("trajectory_kitti_times.txt", times.str());
    }
  }
  out.text("aps.csv", aps_csv(record, summary));
  for (const auto& [instance, map] : summary.sensor_landmarks)
    out.text(sensor_landmarks_file(instance), aps_csv(record, map.landmarks));

  std::vector<RunPlot> plots;
  std::map<std::string, std::string> svgs;
  auto plot = [&](const std::string& file, const std::string& caption, const std::string& svg) {
    out.text(file, svg);
    plots.push_back({file, caption});
    svgs[file] = svg;
  };
  if (record.plots) {
    plot("trajectory.svg", "estimate over the ground truth, x-y, coloured by its error",
         trajectory_svg(record, summary));
    if (has_vertical_motion(record))
      plot("trajectory_side.svg", "the same from the side, x-z",
           trajectory_svg(record, summary, PlotPlane::kXZ));
    plot("error.svg", "absolute trajectory error over time", error_svg(record, summary));
    plot("rotation_error.svg", "rotation error over time", rotation_error_svg(record, summary));
    if (record.rpe_enabled)
      plot("rpe.svg", "relative pose error over time", rpe_svg(record, summary));
    plot("eigen.svg", "smallest eigenvalue per sensor and of the estimator", eigen_svg(record));
  }
  out.text("provenance.json", provenance_json(record));
  // Last: the summaries appear only once everything they refer to exists.
  const ReportDocument report = run_report(record, summary, plots);
  out.text("report.md", render_markdown(report));
  out.text("report.html", render_html(report, svgs));
  out.text("metrics.json", metrics_json(record, summary));
  folder.commit();
  // The files' final paths, where the caller finds them.
  for (std::string& f : summary.files)
    f = (fs::path(dir) / fs::path(f).filename()).string();
  return summary;
}

}  // namespace wisp
