// config/wifi_ilc.yaml end to end on the real ILC floor F4 walks: maps 20 walks, tracks the 6
// held out, and reports its own error next to the NN / WKNN fingerprint baselines.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

namespace fs = std::filesystem;

bool have_ilc() {
  return fs::exists(fs::path(WISP_DATA_DIR) / "wifi/ilc-site2-F4/path_data_files");
}

TEST(WifiIlcE2E, TracksHeldOutWalksWithinTheWknnBar) {
  if (!have_ilc()) GTEST_SKIP() << "no " << WISP_DATA_DIR << "/wifi/ilc-site2-F4 (shared data)";
  TempDir out;
  const CliResult r = run_wisp("run config/wifi_ilc.yaml --quiet --output " + out.str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = nlohmann::json::parse(read_file(out.file("metrics.json")));
  const auto& s = m.at("sensors").at("wifi_rssi");
  // The bar is tracking <= 1.3x WKNN; the goal, below it, on RMSE and median
  // (measured figures: plugins/wifi_rssi/README.md).
  EXPECT_EQ(s.at("tracking_scans").get<double>(), 97);
  EXPECT_GE(s.at("fixes").get<double>(), 95);
  const double ate = m.at("ate_rmse_m").get<double>();
  const double trk = s.at("tracking_rmse_m").get<double>();
  const double wknn = s.at("baselines.wknn_rmse_m").get<double>();
  EXPECT_NEAR(ate, trk, 1e-6);  // one graph node per fix, no alignment
  EXPECT_LT(trk, 16.0);
  EXPECT_LT(trk, wknn);
  EXPECT_LE(trk, 1.3 * wknn);
  EXPECT_LE(s.at("tracking_median_m").get<double>(), s.at("baselines.wknn_median_m").get<double>());
  EXPECT_GT(wknn, 10.0);  // held-out walks are far from any fingerprint (data README)
  EXPECT_GT(s.at("baselines.nn_rmse_m").get<double>(), 10.0);
  EXPECT_GT(s.at("aps").get<double>(), 1000);
  EXPECT_EQ(s.at("warnings.time_backwards").get<double>(), 0);
}

// The saved map holds the path-loss fits and the fingerprints; the GP over the readings is
// not saved (load_map rebuilds it from the fingerprints' readings), so this is the
// log-distance model's round trip.
TEST(WifiIlcE2E, MapSavedByOneRunTracksTheSameInTheNext) {
  if (!have_ilc()) GTEST_SKIP() << "no " << WISP_DATA_DIR << "/wifi/ilc-site2-F4 (shared data)";
  TempDir a, b, map;
  const std::string model = " --set sensors.0.model.kind=log_distance";
  ASSERT_EQ(run_wisp("run config/wifi_ilc.yaml --quiet --output " + a.str() + model +
                     " --set sensors.0.save_map=" + map.str())
                .exit_code,
            0);
  EXPECT_TRUE(fs::exists(map.file("aps.csv")));
  EXPECT_TRUE(fs::exists(map.file("radiomap.csv")));
  // Only the held-out walks, from the saved map.
  const CliResult r = run_wisp("run config/wifi_ilc.yaml --quiet --output " + b.str() + model +
                               " --set sensors.0.load_map=" + map.str() +
                               " --set 'sources.0.map_walks=[]' --set 'sources.0.exclude=[" +
                               "1,2,3,4,6,7,8,9,11,12,13,14,16,17,18,19,21,22,23,24]'");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto ma = nlohmann::json::parse(read_file(a.file("metrics.json")));
  const auto mb = nlohmann::json::parse(read_file(b.file("metrics.json")));
  EXPECT_EQ(mb.at("sensors").at("wifi_rssi").at("mapping_scans").get<double>(), 0);
  EXPECT_NEAR(ma.at("ate_rmse_m").get<double>(), mb.at("ate_rmse_m").get<double>(), 1e-9);
  EXPECT_NEAR(ma.at("sensors").at("wifi_rssi").at("baselines.wknn_rmse_m").get<double>(),
              mb.at("sensors").at("wifi_rssi").at("baselines.wknn_rmse_m").get<double>(), 1e-9);
}

// Issue 18's bar on the dense floor: the GP radio map's online fixes, held to the floor's
// walkable area, beat WKNN's RMSE and median with the same survey, every fifth walk held out,
// and their calibrated 95 % ellipses hold at least 85 % of the errors; no fix lies off the
// mapped area.
TEST(WifiIlcE2E, GpFixesBeatWknnOnTheDenseFloorWithEllipsesThatHoldTheErrors) {
  const std::string floor = std::string(WISP_DATA_DIR) + "/wifi/ilc-site1-F2/path_data_files";
  if (!fs::exists(floor)) GTEST_SKIP() << "no " << floor << " (shared data)";
  TempDir out, side;  // the estimates beside the run's folder, which is replaced whole
  const std::string estimates = side.file("estimates.csv");
  const CliResult r = run_wisp("run config/wifi_ilc.yaml --quiet --output " + out.str() +
                               " --set outputs.plots=false --set sources.0.path=" + floor +
                               " --set 'sources.0.test_walks=[]' --set sources.0.test_every=5" +
                               " --set sensors.0.estimates_file=" + estimates);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = nlohmann::json::parse(read_file(out.file("metrics.json")));
  const auto& s = m.at("sensors").at("wifi_rssi");
  const double gp = s.at("tracking_rmse_m").get<double>();
  const double wknn = s.at("baselines.wknn_rmse_m").get<double>();
  EXPECT_GE(s.at("tracking_count").get<double>(), 230);
  EXPECT_LT(gp, 0.85 * wknn) << "GP " << gp << " m, WKNN " << wknn << " m";
  EXPECT_LE(s.at("tracking_median_m").get<double>(), s.at("baselines.wknn_median_m").get<double>());
  EXPECT_LT(s.at("tracking_max_m").get<double>(), s.at("baselines.wknn_max_m").get<double>());
  // The fraction of errors inside each fix's own 95 % ellipse, from the estimates file.
  std::istringstream lines(read_file(estimates));
  std::string line;
  std::getline(lines, line);
  int inside = 0, total = 0;
  while (std::getline(lines, line)) {
    std::vector<std::string> f;
    std::stringstream ss(line);
    for (std::string v; std::getline(ss, v, ',');) f.push_back(v);
    f.resize(17);
    if (f[1].empty() || f[9].empty() || f[11].empty()) continue;
    const double dx = std::stod(f[1]) - std::stod(f[9]), dy = std::stod(f[2]) - std::stod(f[10]);
    const double a = std::stod(f[11]), b = std::stod(f[12]), c = std::stod(f[13]);
    const double d2 = (c * dx * dx - 2 * b * dx * dy + a * dy * dy) / (a * c - b * b);
    inside += d2 <= 5.991 ? 1 : 0;
    ++total;
  }
  ASSERT_GT(total, 200);
  EXPECT_GE(static_cast<double>(inside) / total, 0.85) << inside << " of " << total;
}

}  // namespace
}  // namespace wisp::test
