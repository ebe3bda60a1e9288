// The phone's own motion on the real dense floor (ILC site1 F2): PDR alone per walk (through
// bench_pdr_ilc's table) and config/wifi_pdr_ilc.yaml, PDR + WiFi against WKNN on the same
// held-out scans.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

namespace fs = std::filesystem;

const char* const kFloor = "wifi/ilc-site1-F2/path_data_files";

bool have_floor() { return fs::exists(fs::path(WISP_DATA_DIR) / kFloor); }

TEST(WifiPdrIlcE2E, PdrAloneBeatsTheCompetitionsPdrOnEveryWalk) {
  if (!have_floor()) GTEST_SKIP() << "no " << WISP_DATA_DIR << "/" << kFloor << " (shared data)";
  const std::string bench = std::string(WISP_BINARY_DIR) + "/bench/bench_pdr_ilc";
  if (!fs::exists(bench)) GTEST_SKIP() << bench << " is not built";
  TempDir out;
  const int rc = std::system((shell_quote(bench) + " --table-only --json " +
                              shell_quote(out.file("pdr.json")) + " > /dev/null 2>&1")
                                 .c_str());
  ASSERT_EQ(rc, 0);
  const auto j = nlohmann::json::parse(read_file(out.file("pdr.json")));
  const auto& pdr = j.at("+ gyroscope between rotation vectors (pdr defaults)");
  const auto& plain = j.at("baseline: fixed 0.7 m stride, raw rotation-vector yaw");
  // Every walk with >= 3 waypoints is scored (the competition's code fails on 22 of 95).
  EXPECT_EQ(pdr.at("walks_eligible").get<int>(), 95);
  EXPECT_EQ(pdr.at("walks_scored").get<int>(), 95);
  // The bar: below the competition's own PDR (median 1.89 m, mean 2.58 m). Measured here:
  // median 0.96 m, mean 1.00 m; the plain baseline 1.21 / 1.30 m.
  EXPECT_LT(pdr.at("median_m").get<double>(), 1.2);
  EXPECT_LT(pdr.at("mean_m").get<double>(), 1.3);
  EXPECT_LT(pdr.at("median_m").get<double>(), plain.at("median_m").get<double>());
  // Weinberg's K of the defaults fits this walker: a free-scale fit changes little.
  EXPECT_NEAR(pdr.at("scale_median").get<double>(), 1.0, 0.05);
}

TEST(WifiPdrIlcE2E, PdrAndWifiInTheGraphBeatWknnByAThirdOnHeldOutWalks) {
  if (!have_floor()) GTEST_SKIP() << "no " << WISP_DATA_DIR << "/" << kFloor << " (shared data)";
  TempDir out;
  const CliResult r = run_wisp("run config/wifi_pdr_ilc.yaml --quiet --output " + out.str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = nlohmann::json::parse(read_file(out.file("metrics.json")));
  const auto& w = m.at("sensors").at("wifi_rssi");
  const auto& pdr = m.at("sensors").at("pdr");
  EXPECT_EQ(m.at("ate_alignment").get<std::string>(), "none");
  // Every held-out scan has its pose (the pdr cuts at each scan).
  EXPECT_EQ(m.at("matched_poses").get<double>(), w.at("baselines.wknn_count").get<double>());
  EXPECT_EQ(pdr.at("breaks").get<double>(), 20);  // 21 held-out walks end to end
  EXPECT_GT(pdr.at("steps").get<double>(), 900);
  // The bar: mean and median <= 0.7x WKNN's on the same scans. Measured: 4.06 / 3.06 m
  // against WKNN's 7.09 / 5.05 m (0.57x / 0.61x).
  const double mean = m.at("ate_mean_m").get<double>(), median = m.at("ate_median_m").get<double>();
  EXPECT_LE(mean, 0.7 * w.at("baselines.wknn_mean_m").get<double>());
  EXPECT_LE(median, 0.7 * w.at("baselines.wknn_median_m").get<double>());
}

TEST(WifiPdrIlcE2E, TheEkfRunsTheSameConfigAndBeatsWknnByAQuarter) {
  if (!have_floor()) GTEST_SKIP() << "no " << WISP_DATA_DIR << "/" << kFloor << " (shared data)";
  TempDir out;
  const CliResult r = run_wisp(
      "run config/wifi_pdr_ilc.yaml --quiet --output " + out.str() +
      " --set 'estimator={type: ekf, initial: {sigma_xy_m: 1000, sigma_theta_rad: 10}}'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = nlohmann::json::parse(read_file(out.file("metrics.json")));
  const auto& w = m.at("sensors").at("wifi_rssi");
  // Measured: 4.86 / 3.43 m (0.69x / 0.68x WKNN): a filter, where the graph smooths.
  EXPECT_LE(m.at("ate_mean_m").get<double>(), 0.75 * w.at("baselines.wknn_mean_m").get<double>());
  EXPECT_LE(m.at("ate_median_m").get<double>(), 0.75 * w.at("baselines.wknn_median_m").get<double>());
  // The fixes' covariances were inflated by what the survey measured of them.
  EXPECT_GT(w.at("tracking.covariance_inflation.model").get<double>(), 2.0);
}

}  // namespace
}  // namespace wisp::test
