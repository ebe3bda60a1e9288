// The default simulated world end to end: `wisp run config/sim_corridor.yaml` runs the
// corridor (WiFi and RGB-D yielded, odometry and beacon ranges consumed) accurately, and
// `wisp simulate` exports the same sequence byte-identically twice. Its speed (the minute the
// issue allows) is measured by bench/sim_scenario.cpp, not here: machines are shared.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

namespace fs = std::filesystem;

TEST(SimCorridorE2E, DefaultCorridorRunsEndToEnd) {
  TempDir out;
  const CliResult r = run_wisp("run config/sim_corridor.yaml --quiet --output " + out.str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto metrics = nlohmann::json::parse(read_file(out.file("metrics.json")));
  EXPECT_LT(metrics.at("ate_rmse_m").get<double>(), 0.1) << r.output;
  const std::string text = metrics.dump();
  EXPECT_NE(text.find("\"frames\""), std::string::npos);
}

TEST(SimCorridorE2E, SimulateExportsTheSameFilesTwice) {
  TempDir a, b;
  const std::string args = "simulate config/sim_occlusion.yaml --set sources.0.robot.max_duration_s=1 "
                           "--output ";
  const CliResult ra = run_wisp(args + a.str());
  ASSERT_EQ(ra.exit_code, 0) << ra.output;
  ASSERT_EQ(run_wisp(args + b.str()).exit_code, 0);
  size_t files = 0;
  for (const auto& e : fs::recursive_directory_iterator(a.str())) {
    if (!e.is_regular_file()) continue;
    const fs::path rel = fs::relative(e.path(), a.str());
    EXPECT_EQ(read_file(e.path().string()), read_file((fs::path(b.str()) / rel).string())) << rel;
    ++files;
  }
  EXPECT_EQ(files, 10u + 2 * 16u);  // the documented files + 16 frames of rgb and depth
  EXPECT_NE(read_file(a.file("aps.csv")).find("02:00:00:00:01:2b"), std::string::npos);
}

}  // namespace
}  // namespace wisp::test
