#include "outputs/write_outputs.hpp"

#include <filesystem>
#include <system_error>

#include "outputs/aps_csv.hpp"
#include "outputs/ate_errors_csv.hpp"
#include "outputs/atomic_file.hpp"
#include "outputs/metrics_json.hpp"
#include "outputs/report_md.hpp"
#include "outputs/run_plots.hpp"
#include "provenance.hpp"
#include "wisp/error.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;

void create_directory(const std::string& dir) {
  std::error_code error;
  fs::create_directories(dir, error);
  if (error || !fs::is_directory(dir))
    throw Error("cannot create output directory " + dir + ": " +
                    (error ? error.message() : "a file of that name exists"),
                kExitFailure);
}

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
    const std::string path = path_of(name);
    write_atomically_with(path, [&](const std::string& temporary) {
      write_tum(trajectory, temporary);
    });
    summary_.files.push_back(path);
  }

 private:
  std::string path_of(const std::string& name) const { return (fs::path(dir_) / name).string(); }

  std::string dir_;
  OutputSummary& summary_;
};

}  // namespace

OutputSummary write_outputs(const RunRecord& record, const std::string& dir) {
  create_directory(dir);
  OutputSummary summary;
  static_cast<RunEvaluation&>(summary) = evaluate_run(record);
  OutputDirectory out(dir, summary);

  out.trajectory("trajectory.tum", record.estimate);
  if (!record.online.empty()) out.trajectory("trajectory_online.tum", record.online);
  if (!record.groundtruth.empty()) out.trajectory("groundtruth.tum", record.groundtruth);
  if (summary.has_ate) {
    out.trajectory("trajectory_aligned.tum", summary.ate.aligned_estimate);
    out.text("ate_errors.csv", ate_errors_csv(summary.ate));
  }
  out.text("aps.csv", aps_csv(record, summary));
  if (record.plots) {
    out.text("trajectory.svg", trajectory_svg(record, summary));
    out.text("error.svg", error_svg(record, summary));
    out.text("eigen.svg", eigen_svg(record));
  }
  out.text("provenance.json", provenance_json(record));
  // Last: the summaries appear only once everything they refer to exists.
  out.text("report.md", report_markdown(record, summary));
  out.text("metrics.json", metrics_json(record, summary));
  return summary;
}

}  // namespace wisp
