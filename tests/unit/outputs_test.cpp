// Run outputs: the files write_outputs() produces from a hand-built RunRecord (known circle
// trajectory, ground truth offset by a known amount, landmarks with truth, health reports),
// the SVG plot helper, provenance and the progress line.
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "outputs/ate_errors_csv.hpp"
#include "outputs/svg_plot.hpp"
#include "outputs/write_outputs.hpp"
#include "progress.hpp"
#include "provenance.hpp"
#include "run_record.hpp"
#include "wisp/error.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr double kOffset = 0.3;  // estimate = truth + (kOffset, 0, 0)

class ScratchDir {
 public:
  ScratchDir() {
    static int counter = 0;
    path_ = fs::temp_directory_path() /
            ("wisp_outputs_test_" + std::to_string(::getpid()) + "_" + std::to_string(counter++));
    fs::remove_all(path_);
  }
  ~ScratchDir() {
    std::error_code ignored;
    fs::remove_all(path_, ignored);
  }
  std::string str() const { return path_.string(); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }

 private:
  fs::path path_;
};

std::string read(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

std::vector<std::string> lines(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string line; std::getline(in, line);) out.push_back(line);
  return out;
}

std::vector<std::string> split(const std::string& line, char sep = ',') {
  std::vector<std::string> out;
  std::string field;
  std::istringstream in(line);
  while (std::getline(in, field, sep)) out.push_back(field);
  if (!line.empty() && line.back() == sep) out.push_back("");
  return out;
}

// 100 poses on a circle of radius 5 m, heading along the tangent, 10 Hz.
Trajectory circle(const Eigen::Vector3d& offset) {
  Trajectory t;
  for (int i = 0; i < 100; ++i) {
    const double a = 2 * M_PI * i / 100.0;
    const Pose2 p(5 * std::cos(a), 5 * std::sin(a), a + M_PI / 2);
    Pose3 pose = Pose3::from_pose2(p);
    pose.t += offset;
    t.push_back({10.0 + 0.1 * i, pose});
  }
  return t;
}

LandmarkEstimate landmark(const std::string& id, const Eigen::Vector3d& position) {
  LandmarkEstimate l;
  l.id = id;
  l.position = position;
  return l;
}

RunRecord make_record(Alignment alignment) {
  RunRecord r;
  r.name = "circle";
  r.seed = 7;
  r.config_path = "config/circle.yaml";
  r.config_yaml = "abc";
  r.overrides = {"run.seed=7"};
  r.command_line = "wisp run config/circle.yaml --set run.seed=7";
  r.plugins = {{"sim", "sim_source", "1.0.0", PluginKind::kSource, "built-in"},
               {"wifi", "wifi_rssi", "0.2.0", PluginKind::kSensor, "/lib/wifi.so"},
               {"vision", "vision_orb", "0.3.0", PluginKind::kSensor, "/lib/orb.so"},
               {"graph", "graph", "0.1.0", PluginKind::kEstimator, "built-in"}};
  r.groundtruth = circle(Eigen::Vector3d::Zero());
  r.estimate = circle(Eigen::Vector3d(kOffset, 0, 0));
  r.online = r.estimate;
  r.groundtruth_landmarks = {landmark("ap_b", {1, 2, 0}), landmark("ap_a", {4, 0, 1})};
  // Unsorted on purpose; ap_c has no truth; "x,y" needs CSV quoting.
  r.landmarks = {landmark("ap_b", {1 + kOffset, 2, 0}), landmark("x,y", {0, 0, 0}),
                 landmark("ap_a", {4 + kOffset, 0, 1}), landmark("ap_c", {-1, -1, 0})};
  r.landmarks[0].p0_dbm = -40;
  r.landmarks[0].eta = 2;
  r.landmarks[0].sigma_db = 4.5;
  r.landmarks[0].covariance = Eigen::Matrix3d::Identity() * 0.25;
  r.landmarks[0].observations = 12;
  for (int i = 0; i < 20; ++i) {
    r.health["wifi"].push_back({10.0 + 0.5 * i, 300.0 + 10 * i});
    r.health["vision"].push_back({10.0 + 0.5 * i, i % 5 == 0 ? 0.0 : 50.0 + i});
    r.estimator_eigenvalues.push_back({10.0 + 0.5 * i, 1000.0 + i});
  }
  r.plugin_metrics = {{"wifi", {{"scans", 20}}}, {"graph", {{"iterations", 42}}},
                      {"sim", {{"samples_emitted", 240}}}};
  r.sensor_counts = {{"wifi", {20, 80}}, {"vision", {100, 99}}};
  r.samples = 240;
  r.step_ms = {1.0, 2.0, 3.0, 4.0, 10.0};
  r.runtime_s = 1.25;
  r.ate_options.alignment = alignment;
  r.rpe_enabled = true;
  r.rpe_options.delta = 1;
  return r;
}

json metrics_of(const ScratchDir& dir) { return json::parse(read(dir.file("metrics.json"))); }

// --- write_outputs -----------------------------------------------------------------------------

TEST(OutputFiles, WritesEveryFileAndNoTemporaries) {
  ScratchDir dir;
  const OutputSummary summary = write_outputs(make_record(Alignment::kNone), dir.str());
  for (const char* name : {"trajectory.tum", "trajectory_online.tum", "groundtruth.tum", "aps.csv",
                           "metrics.json", "report.md", "trajectory.svg", "error.svg",
                           "eigen.svg", "provenance.json", "trajectory_aligned.tum",
                           "ate_errors.csv", "rotation_error.svg", "rpe.svg", "report.html"})
    EXPECT_TRUE(fs::is_regular_file(dir.file(name))) << name;
  EXPECT_EQ(summary.files.size(), 15u);
  for (const auto& entry : fs::directory_iterator(dir.str()))
    EXPECT_EQ(entry.path().string().find(".partial"), std::string::npos) << entry.path();
  EXPECT_EQ(lines(read(dir.file("trajectory.tum"))).size(), 100u);
}

TEST(OutputFiles, CreatesNestedDirectory) {
  ScratchDir dir;
  write_outputs(make_record(Alignment::kNone), dir.file("a/b/c"));
  EXPECT_TRUE(fs::is_regular_file(dir.file("a/b/c/metrics.json")));
}

TEST(OutputFiles, OptionalTrajectoriesOnlyWhenPresent) {
  ScratchDir dir;
  RunRecord r = make_record(Alignment::kNone);
  r.online.clear();
  r.groundtruth.clear();
  write_outputs(r, dir.str());
  EXPECT_TRUE(fs::exists(dir.file("trajectory.tum")));
  EXPECT_FALSE(fs::exists(dir.file("trajectory_online.tum")));
  EXPECT_FALSE(fs::exists(dir.file("groundtruth.tum")));
  EXPECT_FALSE(fs::exists(dir.file("ate_errors.csv")));  // no truth, no ATE
  EXPECT_FALSE(fs::exists(dir.file("trajectory_aligned.tum")));
}

TEST(OutputFiles, AteErrorsReadBackBitExactAndMatchTheMetrics) {
  ScratchDir dir;
  const OutputSummary summary = write_outputs(make_record(Alignment::kSE3), dir.str());
  ASSERT_TRUE(summary.has_ate);
  const AteErrorSeries series = read_ate_errors_csv(dir.file("ate_errors.csv"));
  ASSERT_EQ(series.errors.size(), summary.ate.errors.size());
  for (size_t i = 0; i < series.errors.size(); ++i) {
    EXPECT_EQ(series.times[i], summary.ate.times[i]);
    EXPECT_EQ(series.errors[i], summary.ate.errors[i]);
    EXPECT_EQ(series.aligned_estimate[i], summary.ate.aligned_estimate[i].pose.t);
    EXPECT_EQ(series.reference[i], summary.ate.reference[i].pose.t);
    EXPECT_NEAR((series.aligned_estimate[i] - series.reference[i]).norm(), series.errors[i], 1e-12);
  }
  EXPECT_EQ(read_tum(dir.file("trajectory_aligned.tum")).size(), series.errors.size());
}

TEST(OutputFiles, AteErrorsReaderNamesFileLineAndColumnOfABadValue) {
  ScratchDir dir;
  fs::create_directories(dir.str());
  const std::string path = dir.file("ate_errors.csv");
  std::ofstream(path) << "time_s,error_m,ref_x_m,ref_y_m,ref_z_m,est_x_m,est_y_m,est_z_m\n"
                         "0,0.1,0,0,0,0.1,0,0\n1,abc,0,0,0,0,0,0\n";
  try {
    read_ate_errors_csv(path);
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find(path + ":3"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("error_m"), std::string::npos) << e.what();
  }
}

TEST(OutputFiles, UnwritableDirectoryThrowsNamingIt) {
  ScratchDir dir;
  write_outputs(make_record(Alignment::kNone), dir.str());
  const std::string blocked = dir.file("metrics.json") + "/sub";  // a file in the way
  try {
    write_outputs(make_record(Alignment::kNone), blocked);
    FAIL() << "expected wisp::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), kExitFailure);
    EXPECT_NE(std::string(e.what()).find(blocked), std::string::npos) << e.what();
  }
}

TEST(OutputFiles, AFolderInTheWayIsNeverReplacedAndNothingIsLeftBehind) {
  ScratchDir dir;
  fs::create_directories(dir.file("aps.csv"));  // a directory where the file should go
  try {
    write_outputs(make_record(Alignment::kNone), dir.str());
    FAIL() << "expected wisp::Error";
  } catch (const Error& e) {
    EXPECT_EQ(e.exit_code(), kExitFailure);
    EXPECT_NE(std::string(e.what()).find(dir.file("aps.csv")), std::string::npos) << e.what();
  }
  EXPECT_TRUE(fs::is_directory(dir.file("aps.csv")));  // what was there stays
  EXPECT_FALSE(fs::exists(dir.file("metrics.json")));
  for (const auto& entry : fs::directory_iterator(fs::path(dir.str()).parent_path()))
    EXPECT_EQ(entry.path().filename().string().find(fs::path(dir.str()).filename().string() +
                                                    ".partial"),
              std::string::npos)
        << entry.path();
}

TEST(OutputFiles, ASecondRunReplacesTheFirstAsAWhole) {
  ScratchDir dir;
  RunRecord first = make_record(Alignment::kNone);
  write_outputs(first, dir.str());
  std::ofstream(dir.file("stale.svg")) << "<svg/>";  // a file only the first run had
  RunRecord second = make_record(Alignment::kSE3);
  second.seed = 99;
  write_outputs(second, dir.str());
  EXPECT_FALSE(fs::exists(dir.file("stale.svg")));
  EXPECT_EQ(metrics_of(dir).at("seed").get<int>(), 99);
  EXPECT_EQ(metrics_of(dir).at("ate_alignment").get<std::string>(), "se3");
}

TEST(OutputMetrics, AteOfKnownOffsetWithoutAlignment) {
  ScratchDir dir;
  const OutputSummary summary = write_outputs(make_record(Alignment::kNone), dir.str());
  ASSERT_TRUE(summary.has_ate);
  const json m = metrics_of(dir);
  EXPECT_NEAR(m["ate_rmse_m"].get<double>(), kOffset, 1e-9);
  EXPECT_NEAR(m["ate_mean_m"].get<double>(), kOffset, 1e-9);
  EXPECT_NEAR(m["ate_median_m"].get<double>(), kOffset, 1e-9);
  EXPECT_NEAR(m["ate_min_m"].get<double>(), kOffset, 1e-9);
  EXPECT_NEAR(m["ate_max_m"].get<double>(), kOffset, 1e-9);
  EXPECT_NEAR(m["ate_std_m"].get<double>(), 0, 1e-9);
  EXPECT_EQ(m["ate_alignment"], "none");
  EXPECT_EQ(m["matched_poses"], 100);
  EXPECT_EQ(m["frames"], 100);
  EXPECT_EQ(m["samples"], 240);
}

TEST(OutputMetrics, TheEarlierAndTheLaterHalfOfThePosesHaveTheirOwnMeanError) {
  ScratchDir dir;
  RunRecord r = make_record(Alignment::kNone);
  // The later half 3 m further off: kOffset + 3 there.
  const size_t n = r.estimate.size();
  for (size_t i = n / 2; i < n; ++i) r.estimate[i].pose.t.x() += 3.0;
  write_outputs(r, dir.str());
  const json m = metrics_of(dir);
  EXPECT_NEAR(m["ate_first_half_mean_m"].get<double>(), kOffset, 1e-9);
  EXPECT_NEAR(m["ate_second_half_mean_m"].get<double>(), kOffset + 3.0, 1e-9);
  EXPECT_NEAR(m["ate_mean_m"].get<double>(), kOffset + 1.5, 1e-9);
}

TEST(OutputMetrics, Se3AlignmentRemovesTheOffset) {
  ScratchDir dir;
  write_outputs(make_record(Alignment::kSE3), dir.str());
  const json m = metrics_of(dir);
  EXPECT_NEAR(m["ate_rmse_m"].get<double>(), 0, 1e-6);
  EXPECT_EQ(m["ate_alignment"], "se3");
  // Aligned, the landmarks with truth coincide with it too.
  EXPECT_NEAR(m["landmarks"]["aligned_position_rmse_m"].get<double>(), 0, 1e-6);
}

TEST(OutputMetrics, NullAteWithoutGroundTruth) {
  ScratchDir dir;
  RunRecord r = make_record(Alignment::kSE3);
  r.groundtruth.clear();
  const OutputSummary summary = write_outputs(r, dir.str());
  EXPECT_FALSE(summary.has_ate);
  const json m = metrics_of(dir);
  for (const char* key : {"ate_rmse_m", "ate_mean_m", "ate_median_m", "ate_std_m", "ate_min_m",
                          "ate_max_m", "ate_first_half_mean_m", "ate_second_half_mean_m"})
    EXPECT_TRUE(m[key].is_null()) << key;
  EXPECT_EQ(m["matched_poses"], 0);
  EXPECT_TRUE(m["rpe"]["rmse_m"].is_null());
  EXPECT_NE(read(dir.file("error.svg")).find("no data"), std::string::npos);
}

TEST(OutputMetrics, TooFewMatchesIsNotAnError) {
  ScratchDir dir;
  RunRecord r = make_record(Alignment::kSE3);
  for (StampedPose& p : r.groundtruth) p.t += 1000;  // nothing associates
  const OutputSummary summary = write_outputs(r, dir.str());
  EXPECT_FALSE(summary.has_ate);
  EXPECT_FALSE(summary.ate_note.empty());
  EXPECT_TRUE(metrics_of(dir)["ate_rmse_m"].is_null());
}

TEST(OutputMetrics, RpeSensorsPluginsAndTiming) {
  ScratchDir dir;
  write_outputs(make_record(Alignment::kNone), dir.str());
  const json m = metrics_of(dir);
  // A constant offset moves no pose relative to another.
  EXPECT_NEAR(m["rpe"]["rmse_m"].get<double>(), 0, 1e-9);
  EXPECT_EQ(m["rpe"]["unit"], "f");
  EXPECT_EQ(m["rpe"]["pairs"], 99);
  EXPECT_EQ(m["sensors"]["wifi"]["samples"], 20);
  EXPECT_EQ(m["sensors"]["wifi"]["measurements"], 80);
  EXPECT_EQ(m["sensors"]["wifi"]["scans"], 20);
  EXPECT_EQ(m["sensors"]["wifi"]["health"]["count"], 20);
  EXPECT_EQ(m["sensors"]["wifi"]["health"]["min"], 300);
  EXPECT_EQ(m["sensors"]["vision"]["health"]["min"], 0);
  EXPECT_EQ(m["estimator"]["iterations"], 42);
  EXPECT_EQ(m["estimator"]["instance"], "graph");
  EXPECT_EQ(m["sources"]["sim"]["samples_emitted"], 240);
  EXPECT_EQ(m["landmarks"]["count"], 4);
  EXPECT_EQ(m["landmarks"]["with_groundtruth"], 2);
  EXPECT_NEAR(m["landmarks"]["position_rmse_m"].get<double>(), kOffset, 1e-12);
  EXPECT_DOUBLE_EQ(m["runtime_s"].get<double>(), 1.25);
  EXPECT_DOUBLE_EQ(m["per_step_ms"]["median"].get<double>(), 3.0);
  EXPECT_DOUBLE_EQ(m["per_step_ms"]["max"].get<double>(), 10.0);
  EXPECT_DOUBLE_EQ(m["per_step_ms"]["mean"].get<double>(), 4.0);
  EXPECT_DOUBLE_EQ(m["per_step_ms"]["p90"].get<double>(), 7.6);  // 4 + 0.6·(10 − 4)
}

TEST(OutputAps, RowsColumnsAndErrors) {
  ScratchDir dir;
  write_outputs(make_record(Alignment::kNone), dir.str());
  const std::vector<std::string> rows = lines(read(dir.file("aps.csv")));
  ASSERT_EQ(rows.size(), 5u);
  EXPECT_EQ(rows[0],
            "id,x,y,z,p0_dbm,eta,sigma_db,cov_xx,cov_xy,cov_yy,observations,gt_x,gt_y,gt_z,error_m");
  EXPECT_EQ(rows[1].substr(0, 5), "ap_a,");
  EXPECT_EQ(rows[2], "ap_b,1.3,2,0,-40,2,4.5,0.25,0,0.25,12,1,2,0,0.3");
  EXPECT_EQ(rows[3], "ap_c,-1,-1,0,nan,nan,nan,nan,nan,nan,0,nan,nan,nan,nan");
  EXPECT_EQ(rows[4].substr(0, 6), "\"x,y\",");
  const std::vector<std::string> a = split(rows[1]);
  ASSERT_EQ(a.size(), 15u);
  EXPECT_NEAR(std::stod(a[14]), kOffset, 1e-9);
}

TEST(OutputAps, NoTruthColumnsWithoutTruthAndHeaderOnlyWhenEmpty) {
  ScratchDir dir;
  RunRecord r = make_record(Alignment::kNone);
  r.groundtruth_landmarks.clear();
  r.landmarks.clear();
  write_outputs(r, dir.str());
  EXPECT_EQ(read(dir.file("aps.csv")),
            "id,x,y,z,p0_dbm,eta,sigma_db,cov_xx,cov_xy,cov_yy,observations\n");
}

// Drops the documented wall-time fields; everything else must match byte for byte.
std::string without_timing_json(const std::string& text) {
  json m = json::parse(text);
  m.erase("runtime_s");
  m.erase("per_step_ms");
  return m.dump(2);
}
std::string without_timing_md(const std::string& text) {
  return text.substr(0, text.find("## Timing"));
}

TEST(OutputDeterminism, TwoWritesDifferOnlyInTiming) {
  ScratchDir a, b;
  RunRecord r = make_record(Alignment::kSE3);
  write_outputs(r, a.str());
  r.runtime_s = 99;
  r.step_ms = {5, 6, 7};
  write_outputs(r, b.str());
  for (const char* name : {"trajectory.tum", "trajectory_online.tum", "groundtruth.tum", "aps.csv",
                           "trajectory.svg", "error.svg", "eigen.svg", "provenance.json"})
    EXPECT_EQ(read(a.file(name)), read(b.file(name))) << name;
  const std::string ma = read(a.file("metrics.json")), mb = read(b.file("metrics.json"));
  EXPECT_NE(ma, mb);
  EXPECT_EQ(without_timing_json(ma), without_timing_json(mb));
  const std::string ra = read(a.file("report.md")), rb = read(b.file("report.md"));
  EXPECT_NE(ra, rb);
  EXPECT_EQ(without_timing_md(ra), without_timing_md(rb));
}

TEST(OutputReport, HasTheTablesAndLinks) {
  ScratchDir dir;
  write_outputs(make_record(Alignment::kNone), dir.str());
  const std::string report = read(dir.file("report.md"));
  for (const char* needle :
       {"# wisp run: circle", "config/circle.yaml", "| seed | 7 |", "| wifi | wifi_rssi | 0.2.0 |",
        "| rmse [m] | mean [m] | median [m] | std [m] | min [m] | max [m] |",
        "| 0.3000 | 0.3000 | 0.3000 | 0.0000 | 0.3000 | 0.3000 |", "### Relative pose error",
        "| vision | 100 | 99 | 20 |", "## Landmarks", "| ap_b |", "trajectory.svg", "error.svg",
        "eigen.svg", "## Timing"})
    EXPECT_NE(report.find(needle), std::string::npos) << needle;
  EXPECT_GT(report.find("## Timing"), report.find("## Landmarks"));  // timing is the tail
}

TEST(OutputPlots, SkippedWhenPlotsAreOff) {
  ScratchDir dir;
  RunRecord r = make_record(Alignment::kNone);
  r.plots = false;
  write_outputs(r, dir.str());
  for (const char* name : {"trajectory.svg", "error.svg", "eigen.svg"})
    EXPECT_FALSE(fs::exists(dir.file(name))) << name;
  EXPECT_EQ(read(dir.file("report.md")).find("trajectory.svg"), std::string::npos);
}

TEST(OutputPlots, SvgsAreDrawnWithLegends) {
  ScratchDir dir;
  write_outputs(make_record(Alignment::kSE3), dir.str());
  const std::string trajectory = read(dir.file("trajectory.svg"));
  EXPECT_EQ(trajectory.rfind("<svg", 0), 0u);
  EXPECT_NE(trajectory.find("</svg>"), std::string::npos);
  EXPECT_NE(trajectory.find("<polyline"), std::string::npos);
  for (const char* label : {"ground truth", "estimate (aligned: se3)", "landmarks (truth)",
                            "landmarks (estimate)", "start", ">ap_b<", "x [m]", "y [m]"})
    EXPECT_NE(trajectory.find(label), std::string::npos) << label;

  const std::string error = read(dir.file("error.svg"));
  EXPECT_EQ(error.rfind("<svg", 0), 0u);
  EXPECT_NE(error.find("<polyline"), std::string::npos);
  EXPECT_NE(error.find("rmse"), std::string::npos);

  // vision reports zeros next to wifi's hundreds: a log axis with one series per sensor.
  const std::string eigen = read(dir.file("eigen.svg"));
  EXPECT_EQ(eigen.rfind("<svg", 0), 0u);
  for (const char* label : {">wifi<", ">vision<", ">estimator (graph)<", "log scale"})
    EXPECT_NE(eigen.find(label), std::string::npos) << label;
}

TEST(OutputPlots, NoDataPlotsStillExist) {
  ScratchDir dir;
  RunRecord r;
  write_outputs(r, dir.str());
  for (const char* name : {"trajectory.svg", "error.svg", "eigen.svg"}) {
    const std::string svg = read(dir.file(name));
    EXPECT_EQ(svg.rfind("<svg", 0), 0u) << name;
    EXPECT_NE(svg.find("no data"), std::string::npos) << name;
  }
  EXPECT_TRUE(metrics_of(dir)["ate_rmse_m"].is_null());
}

// --- svg_plot ----------------------------------------------------------------------------------

svg::PlotOptions plot_options(const std::string& title, int width, int height) {
  svg::PlotOptions o;
  o.title = title;
  o.x_label = "x";
  o.y_label = "y";
  o.width = width;
  o.height = height;
  return o;
}

TEST(SvgPlot, NiceStepsAreOneTwoFive) {
  EXPECT_DOUBLE_EQ(svg::nice_step(10, 5), 2);
  EXPECT_DOUBLE_EQ(svg::nice_step(1, 4), 0.2);
  EXPECT_DOUBLE_EQ(svg::nice_step(1, 2), 0.5);
  EXPECT_DOUBLE_EQ(svg::nice_step(0.07, 7), 0.01);
  EXPECT_DOUBLE_EQ(svg::nice_step(900, 6), 200);
  const std::vector<double> ticks = svg::nice_ticks(-0.3, 1.05, 6);
  const std::vector<double> expected = {-0.2, 0, 0.2, 0.4, 0.6, 0.8, 1.0};
  ASSERT_EQ(ticks.size(), expected.size());
  for (size_t i = 0; i < ticks.size(); ++i) EXPECT_NEAR(ticks[i], expected[i], 1e-12);
}

TEST(SvgPlot, RendersLinesMarkersLegendAndEscapes) {
  svg::Plot plot(plot_options("A & B", 400, 300));
  plot.add_line("first <series>", {0, 1, 2, NAN, 4, 5}, {0, 1, 4, 9, 16, 25});
  plot.add_markers("points", {1, 2}, {3, 4}, {}, {"p1", "p2"});
  plot.add_hline("limit", 10, {"#ff0000", 1, true});
  const std::string svg = plot.render();
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("A &amp; B"), std::string::npos);
  EXPECT_NE(svg.find("first &lt;series&gt;"), std::string::npos);
  EXPECT_NE(svg.find(">points<"), std::string::npos);
  EXPECT_NE(svg.find(">p2<"), std::string::npos);
  EXPECT_NE(svg.find("stroke-dasharray"), std::string::npos);
  // The NaN splits the line in two pieces.
  size_t polylines = 0;
  for (size_t at = svg.find("<polyline"); at != std::string::npos; at = svg.find("<polyline", at + 1))
    ++polylines;
  EXPECT_EQ(polylines, 2u);
  EXPECT_EQ(svg, plot.render());  // deterministic
}

TEST(SvgPlot, LogAxisLabelsDecadesAndClampsZeros) {
  svg::PlotOptions options = plot_options("", 400, 300);
  options.log_y = true;
  options.log_floor = 1e-3;
  svg::Plot plot(options);
  plot.add_line("series", {0, 1, 2, 3}, {0, 1, 100, 1e5});
  const std::string svg = plot.render();
  for (const char* label : {">0.001<", ">1<", ">100<", ">1e5<"})
    EXPECT_NE(svg.find(label), std::string::npos) << label;
  EXPECT_EQ(svg.find("nan"), std::string::npos);
}

TEST(SvgPlot, EqualAspectKeepsOneScale) {
  svg::PlotOptions options = plot_options("", 600, 300);
  options.equal_aspect = true;
  svg::Plot plot(options);
  plot.add_line("l", {0, 1}, {0, 10});  // tall data in a wide plot
  const std::string svg = plot.render();
  // Same step on both axes: both carry the label "10" (y's top, x widened to fit).
  EXPECT_NE(svg.find(">10<"), std::string::npos);
  EXPECT_NE(svg.find(">-10<"), std::string::npos);
}

TEST(SvgPlot, EmptyPlotSaysNoData) {
  svg::Plot plot(plot_options("nothing here", 400, 300));
  plot.add_line("empty", {}, {});
  plot.add_hline("only a reference", 1);
  EXPECT_TRUE(plot.empty());
  const std::string svg = plot.render();
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("no data"), std::string::npos);
  EXPECT_NE(svg.find("nothing here"), std::string::npos);
}

TEST(SvgPlot, SinglePointDoesNotDivideByZero) {
  svg::PlotOptions options = plot_options("", 200, 200);
  options.equal_aspect = true;
  svg::Plot plot(options);
  plot.add_markers("one", {3}, {3});
  const std::string svg = plot.render();
  EXPECT_EQ(svg.find("nan"), std::string::npos);
  EXPECT_EQ(svg.find("inf"), std::string::npos);
}

// --- provenance --------------------------------------------------------------------------------

TEST(Provenance, Sha256OfKnownStrings) {
  EXPECT_EQ(sha256_hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(sha256_hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
}

TEST(Provenance, JsonNamesConfigPluginsAndBuild) {
  ScratchDir dir;
  write_outputs(make_record(Alignment::kNone), dir.str());
  const json p = json::parse(read(dir.file("provenance.json")));
  EXPECT_EQ(p["config_sha256"], "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(p["config"], "abc");
  EXPECT_EQ(p["config_path"], "config/circle.yaml");
  EXPECT_EQ(p["overrides"], json::array({"run.seed=7"}));
  EXPECT_EQ(p["command_line"], "wisp run config/circle.yaml --set run.seed=7");
  EXPECT_EQ(p["seed"], 7);
  ASSERT_EQ(p["plugins"].size(), 4u);
  EXPECT_EQ(p["plugins"][1]["instance"], "wifi");
  EXPECT_EQ(p["plugins"][1]["file"], "/lib/wifi.so");
  EXPECT_EQ(p["plugins"][1]["version"], "0.2.0");
  EXPECT_EQ(p["wisp_version"], WISP_VERSION_STRING);
  EXPECT_EQ(p["api_version"], WISP_API_VERSION);
  EXPECT_EQ(p["git_commit"], wisp_git_commit());
  EXPECT_FALSE(p["git_commit"].get<std::string>().empty());
  EXPECT_FALSE(p["compiler"].get<std::string>().empty());
}

// --- progress ----------------------------------------------------------------------------------

// A clock the test moves by hand.
struct FakeClock {
  Progress::Clock::time_point now{};
  Progress::Now function() {
    return [this] { return now; };
  }
  void advance(std::chrono::milliseconds ms) { now += ms; }
};

size_t count(const std::string& text, char c) {
  return static_cast<size_t>(std::count(text.begin(), text.end(), c));
}

TEST(Progress, NonTtyLogsEveryTenPercent) {
  std::ostringstream out;
  FakeClock clock;
  Progress progress(out, false, false, size_t{1000}, clock.function());
  for (size_t done = 1; done <= 1000; ++done) {
    clock.advance(std::chrono::milliseconds(1));
    progress.update(done, 0.01 * static_cast<double>(done));
  }
  progress.finish();
  const std::vector<std::string> logged = lines(out.str());
  ASSERT_EQ(logged.size(), 11u);  // 10 %, 20 % ... 100 %, then done
  EXPECT_EQ(logged[0].rfind("progress: 10% 100/1000 steps, 1000.0 steps/s, ETA 1 s", 0), 0u)
      << logged[0];
  EXPECT_EQ(logged[10].rfind("done: 1000/1000 steps", 0), 0u) << logged[10];
  EXPECT_EQ(out.str().find('\r'), std::string::npos);
}

TEST(Progress, NonTtyWithoutTotalLogsEveryFiveSeconds) {
  std::ostringstream out;
  FakeClock clock;
  Progress progress(out, false, false, std::nullopt, clock.function());
  for (size_t done = 1; done <= 120; ++done) {
    clock.advance(std::chrono::milliseconds(100));  // 12 s in all
    progress.update(done, static_cast<double>(done));
  }
  EXPECT_EQ(lines(out.str()).size(), 2u);  // at 5 s and 10 s
  progress.finish();
  EXPECT_EQ(lines(out.str()).size(), 3u);
}

TEST(Progress, TtyRedrawsOneLineAtMostTenTimesASecond) {
  std::ostringstream out;
  FakeClock clock;
  Progress progress(out, false, true, size_t{1000}, clock.function());
  for (size_t done = 1; done <= 1000; ++done) {
    clock.advance(std::chrono::milliseconds(1));  // one second in all
    progress.update(done, 0);
  }
  progress.finish();
  const std::string text = out.str();
  EXPECT_LE(count(text, '\r'), 12u);
  EXPECT_GE(count(text, '\r'), 9u);
  EXPECT_EQ(count(text, '\n'), 1u);  // one line, ended by finish()
  EXPECT_NE(text.find("[########################] 100% 1000/1000 steps"), std::string::npos);
}

// Characters of each redrawn line (between carriage returns), UTF-8 aware.
std::vector<size_t> redrawn_widths(const std::string& text) {
  std::vector<size_t> widths;
  size_t n = 0;
  for (unsigned char c : text) {
    if (c == '\r' || c == '\n') {
      if (n) widths.push_back(n);
      n = 0;
    } else if ((c & 0xC0) != 0x80) {
      ++n;
    }
  }
  if (n) widths.push_back(n);
  return widths;
}

TEST(Progress, TtyLineStaysShortOfTheTerminalWidthWithTheSensorsState) {
  for (size_t columns : {80u, 40u}) {
    std::ostringstream out;
    FakeClock clock;
    Progress progress(out, false, true, size_t{1000}, clock.function());
    progress.set_width(columns);
    size_t asked = 0;
    progress.set_sensor_status([&] {
      ++asked;
      return "vision_orb: LOST 12 frames, 145 loops | wifi_rssi: 81 APs, 291 fixes, λ≈1e3";
    });
    for (size_t done = 1; done <= 1000; ++done) {
      clock.advance(std::chrono::milliseconds(5));
      progress.update(done, 0.1 * static_cast<double>(done));
    }
    progress.finish();
    EXPECT_GT(asked, 10u);
    for (size_t w : redrawn_widths(out.str())) EXPECT_LT(w, columns) << out.str();
    // The sensors' state before the bar: the bar gives way first.
    if (columns == 80) {
      EXPECT_NE(out.str().find("| vision_orb: LOST 12 frames"), std::string::npos) << out.str();
      EXPECT_EQ(out.str().find("[#"), std::string::npos) << out.str();
    }
  }
}

TEST(Progress, QuietPrintsNothing) {
  std::ostringstream out;
  for (bool tty : {false, true}) {
    Progress progress(out, true, tty, size_t{10});
    for (size_t done = 1; done <= 10; ++done) progress.update(done, 0);
    progress.finish();
  }
  EXPECT_TRUE(out.str().empty());
}

TEST(Progress, FinishTwiceEndsOnce) {
  std::ostringstream out;
  Progress progress(out, false, false, size_t{0});
  progress.finish();
  progress.finish();
  EXPECT_EQ(lines(out.str()).size(), 1u);
}

}  // namespace
}  // namespace wisp
