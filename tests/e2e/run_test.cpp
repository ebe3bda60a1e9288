// `wisp run` end to end: the shipped simulator config runs, writes every output, is accurate
// and reproducible; bad configs and plugins fail with the right exit code and message.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

namespace fs = std::filesystem;

TEST(RunE2E, SimRangeWritesEveryOutputAndMeetsTheAccuracyBound) {
  TempDir out;
  const CliResult r = run_wisp("run config/sim_range.yaml --quiet --output " + out.str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"trajectory.tum", "trajectory_online.tum", "groundtruth.tum", "aps.csv",
                        "metrics.json", "report.md", "trajectory.svg", "error.svg", "eigen.svg",
                        "provenance.json"})
    EXPECT_TRUE(fs::exists(out.file(f))) << f << "\n" << r.output;
  const auto metrics = nlohmann::json::parse(read_file(out.file("metrics.json")));
  // Two laps of a 60 m loop with 0.02 m/sqrt(m) odometry noise: dead reckoning drifts by
  // decimetres to metres; with ranges to six beacons the graph holds the trajectory to
  // 0.022-0.027 m RMSE (seeds 1-8, measured). The bound leaves a 3x margin.
  const double rmse = metrics.at("ate_rmse_m").get<double>();
  EXPECT_LT(rmse, 0.08) << r.output;
  EXPECT_GT(metrics.at("frames").get<int>(), 100);
  EXPECT_EQ(metrics.at("landmarks").at("count").get<int>(), 6);
  EXPECT_LT(metrics.at("landmarks").at("position_rmse_m").get<double>(), 0.3);
  EXPECT_LT(metrics.at("landmarks").at("aligned_position_rmse_m").get<double>(), 0.05);
  EXPECT_TRUE(metrics.contains("per_step_ms"));
  EXPECT_TRUE(metrics.at("per_step_ms").contains("median"));
  EXPECT_TRUE(metrics.at("per_step_ms").contains("p90"));
  EXPECT_TRUE(metrics.contains("sensors"));
  EXPECT_NE(r.output.find("ATE (se3): rmse"), std::string::npos) << r.output;
}

TEST(RunE2E, SameConfigGivesByteIdenticalOutputs) {
  TempDir a, b;
  ASSERT_EQ(run_wisp("run config/sim_range.yaml --quiet --output " + a.str()).exit_code, 0);
  ASSERT_EQ(run_wisp("run config/sim_range.yaml --quiet --output " + b.str()).exit_code, 0);
  for (const char* f : {"trajectory.tum", "groundtruth.tum", "aps.csv", "trajectory.svg"})
    EXPECT_EQ(read_file(a.file(f)), read_file(b.file(f))) << f;
}

TEST(RunE2E, SeedOverrideChangesTheDraws) {
  TempDir a, b;
  ASSERT_EQ(run_wisp("run config/sim_range.yaml --quiet --output " + a.str()).exit_code, 0);
  const CliResult r =
      run_wisp("run config/sim_range.yaml --quiet --set run.seed=2 --output " + b.str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(read_file(a.file("groundtruth.tum")), "");
  EXPECT_NE(read_file(a.file("trajectory.tum")), read_file(b.file("trajectory.tum")));
  const auto prov = nlohmann::json::parse(read_file(b.file("provenance.json")));
  EXPECT_NE(prov.dump().find("run.seed=2"), std::string::npos);
}

TEST(RunE2E, AnExistingRunIsNeverSilentlyOverwritten) {
  TempDir dir;
  const std::string quick = "run config/sim_range.yaml --quiet --set sources.0.robot.laps=1 ";
  // A default folder (run.output) that holds a run: the next free name, printed.
  const std::string base = dir.file("out/range");
  ASSERT_EQ(run_wisp(quick + "--set run.output=" + base).exit_code, 0);
  const CliResult second = run_wisp(quick + "--set run.output=" + base + " --set run.seed=2");
  ASSERT_EQ(second.exit_code, 0) << second.output;
  EXPECT_NE(second.output.find("outputs: " + base + "-2/"), std::string::npos) << second.output;
  EXPECT_EQ(nlohmann::json::parse(read_file(base + "/metrics.json")).at("seed"), 1);
  EXPECT_EQ(nlohmann::json::parse(read_file(base + "-2/metrics.json")).at("seed"), 2);
  // A folder named on the command line: refused before any work, unless --force.
  const CliResult refused = run_wisp(quick + "--output " + base + " --set run.seed=3");
  EXPECT_EQ(refused.exit_code, 2) << refused.output;
  EXPECT_NE(refused.output.find(base + " holds a previous run; --force"), std::string::npos)
      << refused.output;
  EXPECT_EQ(nlohmann::json::parse(read_file(base + "/metrics.json")).at("seed"), 1);
  ASSERT_EQ(run_wisp(quick + "--output " + base + " --set run.seed=3 --force").exit_code, 0);
  EXPECT_EQ(nlohmann::json::parse(read_file(base + "/metrics.json")).at("seed"), 3);
  // A folder holding what no run writes is never replaced, not even with --force.
  fs::create_directories(dir.file("mine"));
  dir.write("mine/notes.txt", "keep me");
  const CliResult foreign = run_wisp(quick + "--output " + dir.file("mine") + " --force");
  EXPECT_EQ(foreign.exit_code, 2) << foreign.output;
  EXPECT_NE(foreign.output.find("'notes.txt'"), std::string::npos) << foreign.output;
  EXPECT_EQ(read_file(dir.file("mine/notes.txt")), "keep me");
  // No staging folder is left beside them.
  for (const auto& entry : fs::directory_iterator(dir.file("out")))
    EXPECT_EQ(entry.path().filename().string().find(".partial"), std::string::npos) << entry.path();
}

TEST(RunE2E, KittiAndEurocOutputsEvaluateToTheRunsOwnAte) {
  TempDir dir;
  const std::string out = dir.file("run");
  ASSERT_EQ(run_wisp("run config/sim_range.yaml --quiet --set sources.0.robot.laps=1 "
                     "--set 'outputs.formats=[kitti, euroc]' --output " + out).exit_code, 0);
  const double ate = nlohmann::json::parse(read_file(out + "/metrics.json")).at("ate_rmse_m");
  for (const std::string& files :
       {std::string("--format kitti --ref " + out + "/groundtruth.kitti --est " + out +
                    "/trajectory.kitti"),
        std::string("--format euroc --ref " + out + "/groundtruth_euroc.csv --est " + out +
                    "/trajectory_euroc.csv --t_max_diff 0.02")}) {
    const CliResult r = run_wisp("eval " + files + " -a --json");
    ASSERT_EQ(r.exit_code, 0) << r.output;
    const double eval = nlohmann::json::parse(r.output).at("ate").at("rmse").get<double>();
    EXPECT_NEAR(eval, ate, 1e-6 * ate) << files;  // the files' 9 significant digits
  }
  const CliResult bad = run_wisp("run config/sim_range.yaml --quiet --set 'outputs.formats=[csv]' "
                                 "--output " + dir.file("bad"));
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("expected kitti or euroc"), std::string::npos) << bad.output;
}

TEST(RunE2E, MalformedYamlIsAConfigErrorWithFileAndLine) {
  TempDir dir;
  const std::string path = dir.write("bad.yaml", "run:\n  seed: 1\nsources: [\n  - type: sim\n");
  const CliResult r = run_wisp("run " + path);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(path + ":"), std::string::npos) << r.output;
}

TEST(RunE2E, UnknownKeyGetsADidYouMean) {
  const CliResult r = run_wisp("run config/sim_range.yaml --set sources.0.robot.sped_mps=1");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("sources[0] (sim).robot.sped_mps: unknown key; did you mean 'speed_mps'?"), std::string::npos) << r.output;
}

TEST(RunE2E, OutOfRangeValueNamesTheKeyAndTheRange) {
  const CliResult r = run_wisp("run config/sim_range.yaml --set sources.0.range.dropout=2");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("range.dropout"), std::string::npos) << r.output;
}

TEST(RunE2E, UnknownPluginIsAPluginLoadError) {
  const CliResult r = run_wisp("run config/sim_range.yaml --set estimator.type=nosuch");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("plugin 'nosuch' (estimator) not found; searched:"), std::string::npos)
      << r.output;
}

TEST(RunE2E, PluginOfAnotherApiVersionIsRefused) {
  TempDir dir;
  const std::string path = dir.write(
      "wrong_api.yaml", std::string("plugin_path: [") + WISP_TEST_PLUGIN_DIR +
                            "]\nsources:\n  - type: wrong_api\nestimator:\n  type: graph\n");
  const CliResult r = run_wisp("run " + path);
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("wisp_plugin_wrong_api.so"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("API version"), std::string::npos) << r.output;
}

TEST(RunE2E, PluginOfTheWrongKindIsRefused) {
  const CliResult r = run_wisp("run config/sim_range.yaml --set estimator.type=odometry");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_NE(r.output.find("is a sensor plugin"), std::string::npos) << r.output;
}

TEST(RunE2E, MissingConfigFileIsAUsageError) {
  const CliResult r = run_wisp("run config/does_not_exist.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("does_not_exist.yaml"), std::string::npos) << r.output;
}

TEST(RunE2E, SensorInputThatNoSourceYieldsIsAConfigError) {
  const CliResult r = run_wisp("run config/sim_range.yaml --set sensors.0.inputs=[odometry]");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("no source yields a stream 'odometry'"), std::string::npos)
      << r.output;
}

TEST(RunE2E, SlidingWindowModeRunsAndStaysAccurate) {
  TempDir out;
  const CliResult r = run_wisp("run config/sim_range.yaml --quiet --set estimator.mode=sliding_window"
                               " --output " + out.str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  // Measured 0.025-0.040 m over seeds 1-8; a fixed lag of 10 s loses little here because
  // the beacons, once initialised, anchor every new pose.
  const auto metrics = nlohmann::json::parse(read_file(out.file("metrics.json")));
  EXPECT_LT(metrics.at("ate_rmse_m").get<double>(), 0.1);
}

}  // namespace
}  // namespace wisp::test
