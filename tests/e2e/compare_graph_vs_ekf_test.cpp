// The graph-vs-EKF experiments (config/compare_graph_vs_ekf_{ilc,herolab}.yaml) end to end on
// a small slice of the real data: the compare file as shipped (its variants, its base), fewer
// walks / a shorter log and fewer seeds, and the table's contents asserted. Skipped, with the
// reason printed, when the shared data is absent.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

namespace fs = std::filesystem;

// The shipped compare file with `slice` appended to every variant's overrides, the base made
// absolute and the seeds replaced; written into `dir`.
std::string sliced_compare(const TempDir& dir, const std::string& name,
                           const std::vector<std::string>& slice, const std::string& seeds) {
  const fs::path config = fs::path(WISP_SOURCE_DIR) / "config";
  YAML::Node c = YAML::LoadFile((config / name).string());
  c["base"] = (config / c["base"].as<std::string>()).string();
  c["seeds"] = YAML::Load(seeds);
  for (YAML::Node v : c["variants"]) {
    if (!v["set"]) v["set"] = YAML::Node(YAML::NodeType::Sequence);
    for (const auto& s : slice) v["set"].push_back(s);
  }
  YAML::Emitter out;
  out << c;
  return dir.write(name, out.c_str());
}

struct Table {
  nlohmann::json j;
  const nlohmann::json& variant(const std::string& name) const {
    for (const auto& v : j.at("variants"))
      if (v.at("name") == name) return v;
    throw std::runtime_error("no variant " + name);
  }
  double mean(const std::string& variant_name, const std::string& field) const {
    return variant(variant_name).at("mean").at(field).get<double>();
  }
};

Table run_compare(const TempDir& dir, const std::string& compare) {
  const CliResult r =
      run_wisp("compare " + compare + " --quiet --output " + dir.file("out"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("| graph |"), std::string::npos) << r.output;
  return {nlohmann::json::parse(read_file(dir.file("out/compare.json")))};
}

// ILC F4, walks 0 and 1, seeds 1 and 2 (the shipped file: walks 0-5, seeds 1-3).
TEST(CompareGraphVsEkfE2E, IlcSliceGraphTracksBetterThanTheEkf) {
  const fs::path data = fs::path(WISP_DATA_DIR) / "wifi/ilc-site2-F4/path_data_files";
  if (!fs::exists(data)) GTEST_SKIP() << "no " << data.string() << " (shared data): skipped";
  TempDir dir;
  const Table t = run_compare(
      dir, sliced_compare(dir, "compare_graph_vs_ekf_ilc.yaml",
                          {"sources.0.map_walks=[0, 1]"}, "[1, 2]"));
  for (const char* v : {"graph", "ekf", "odometry_only"}) {
    SCOPED_TRACE(v);
    ASSERT_EQ(t.variant(v).at("runs").size(), 2u);
    EXPECT_TRUE(std::isfinite(t.mean(v, "ate_rmse_m")));
  }
  // The paper's direction holds on every seed, with a margin (measured: graph 4.25 / 4.30 m,
  // EKF 5.69 / 10.06 m; the full file, walks 0-5, seeds 1-3: 7.73 vs 16.88 m on average).
  const auto& graph_runs = t.variant("graph").at("runs");
  const auto& ekf_runs = t.variant("ekf").at("runs");
  for (size_t i = 0; i < graph_runs.size(); ++i)
    EXPECT_LT(graph_runs[i].at("ate_rmse_m").get<double>(),
              0.9 * ekf_runs[i].at("ate_rmse_m").get<double>())
        << "seed " << graph_runs[i].at("seed");
  // Measured figures (mean over the two seeds), within 15 %: they move only when a model does.
  EXPECT_NEAR(t.mean("graph", "ate_rmse_m"), 4.28, 0.15 * 4.28);
  EXPECT_NEAR(t.mean("odometry_only", "ate_rmse_m"), 5.05, 0.15 * 5.05);
  // AP-map error against the survey reference (itself a few metres off: see plugins/ilc):
  // measured 23.8 m (graph) and 25.5 m (EKF); both backends are far from the reference.
  EXPECT_NEAR(t.mean("graph", "landmark_rmse_m"), 23.8, 0.1 * 23.8);
  EXPECT_NEAR(t.mean("ekf", "landmark_rmse_m"), 25.5, 0.1 * 25.5);
}

// herolab Dataset1, its first 1800 samples (600 rows: pose, odometry, scan), seeds 1 and 2.
TEST(CompareGraphVsEkfE2E, HerolabSliceApEstimates) {
  const fs::path data = fs::path(WISP_DATA_DIR) / "wifi/herolab-robot/Dataset1.datalog";
  if (!fs::exists(data)) GTEST_SKIP() << "no " << data.string() << " (shared data): skipped";
  TempDir dir;
  const Table t = run_compare(
      dir, sliced_compare(dir, "compare_graph_vs_ekf_herolab.yaml", {"run.max_samples=1800"},
                          "[1, 2]"));
  // No direction is asserted here (the bar is on the simulation and ILC): the EKF is
  // the better of the two on this log, and neither locates the AP. Measured (seeds 1, 2):
  // ATE graph 0.224 / 0.273 m, EKF 0.025 / 0.050 m; AP error after alignment graph 7.46 m,
  // EKF 6.53 m (the whole log, seeds 1-3: 7.72 vs 4.27 m). The AP at (9, 0) lies beyond the
  // robot's reach (x <= 7.2 m) and the isotropic path-loss model leaves 6-10 dB residuals
  // (plugins/wifi_rssi README, "herolab"), so every fit pulls the AP toward the robot.
  for (const char* v : {"graph", "ekf"}) {
    SCOPED_TRACE(v);
    ASSERT_EQ(t.variant(v).at("runs").size(), 2u);
  }
  EXPECT_NEAR(t.mean("graph", "landmark_rmse_m"), 7.46, 0.1 * 7.46);
  EXPECT_NEAR(t.mean("ekf", "landmark_rmse_m"), 6.53, 0.1 * 6.53);
  EXPECT_NEAR(t.mean("graph", "ate_rmse_m"), 0.248, 0.25 * 0.248);
  EXPECT_LT(t.mean("ekf", "ate_rmse_m"), 0.1);
  // Every pseudo-AP was estimated by both (five antennas, five landmarks with truth).
  for (const char* v : {"graph", "ekf"}) {
    const auto m = nlohmann::json::parse(
        read_file(dir.file(std::string("out/") + v + "/seed_1/metrics.json")));
    EXPECT_EQ(m.at("landmarks").at("with_groundtruth").get<int>(), 5) << v;
  }
}

}  // namespace
}  // namespace wisp::test
