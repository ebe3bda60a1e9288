// config/wifi_ilc.yaml end to end on the real ILC floor F4 walks: maps 20 walks, tracks the 6
// held out, and reports its own error next to the NN / WKNN fingerprint baselines.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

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
  // Measured: 97 held-out scans, all fixed; tracking 14.15 m RMSE (= ate_rmse_m), WKNN
  // 17.92 m, NN 19.12 m. The bar is tracking <= 1.3x WKNN; the goal, below it.
  EXPECT_EQ(s.at("tracking_scans").get<double>(), 97);
  EXPECT_GE(s.at("fixes").get<double>(), 95);
  const double ate = m.at("ate_rmse_m").get<double>();
  const double trk = s.at("tracking_rmse_m").get<double>();
  const double wknn = s.at("baselines.wknn_rmse_m").get<double>();
  EXPECT_NEAR(ate, trk, 1e-6);  // one graph node per fix, no alignment
  EXPECT_LT(trk, 16.0);
  EXPECT_LT(trk, wknn);
  EXPECT_LE(trk, 1.3 * wknn);
  EXPECT_GT(wknn, 10.0);  // held-out walks are far from any fingerprint (data README)
  EXPECT_GT(s.at("baselines.nn_rmse_m").get<double>(), 10.0);
  EXPECT_GT(s.at("aps").get<double>(), 1000);
  EXPECT_EQ(s.at("warnings.time_backwards").get<double>(), 0);
}

TEST(WifiIlcE2E, MapSavedByOneRunTracksTheSameInTheNext) {
  if (!have_ilc()) GTEST_SKIP() << "no " << WISP_DATA_DIR << "/wifi/ilc-site2-F4 (shared data)";
  TempDir a, b, map;
  ASSERT_EQ(run_wisp("run config/wifi_ilc.yaml --quiet --output " + a.str() +
                     " --set sensors.0.save_map=" + map.str())
                .exit_code,
            0);
  EXPECT_TRUE(fs::exists(map.file("aps.csv")));
  EXPECT_TRUE(fs::exists(map.file("radiomap.csv")));
  // Only the held-out walks, from the saved map.
  const CliResult r = run_wisp("run config/wifi_ilc.yaml --quiet --output " + b.str() +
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

}  // namespace
}  // namespace wisp::test
