// `wisp results` end to end: a run's folder and `wisp eval --save_results` files side by side.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

std::string traj_file(const std::string& name) {
  return std::string(WISP_DATA_DIR) + "/traj/" + name;
}

TEST(ResultsE2E, TabulatesARunAndEvalResultsSideBySide) {
  const std::string ref = traj_file("fr2_desk_groundtruth.txt"), est = traj_file("fr2_desk_ORB.txt");
  if (!std::filesystem::exists(est)) GTEST_SKIP() << "real data not found at " << est;
  TempDir dir;
  const std::string run_dir = dir.file("run");
  ASSERT_EQ(run_wisp("run config/sim_range.yaml --quiet --output " + run_dir).exit_code, 0);
  const std::string se3 = dir.file("se3.json"), sim3 = dir.file("sim3.json");
  ASSERT_EQ(run_wisp("eval --ref " + ref + " --est " + est + " -a --save_results " + se3).exit_code, 0);
  const CliResult sim = run_wisp("eval --ref " + ref + " --est " + est +
                                 " -as --delta 1 --delta_unit m --save_results " + sim3);
  ASSERT_EQ(sim.exit_code, 0) << sim.output;

  const CliResult r = run_wisp("results " + run_dir + " " + se3 + " " + sim3 + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto rows = nlohmann::json::parse(r.output);
  ASSERT_EQ(rows.size(), 5u) << r.output;  // run: ATE, RPE; se3: ATE; sim3: ATE, RPE
  const auto metrics = nlohmann::json::parse(read_file(run_dir + "/metrics.json"));
  EXPECT_EQ(rows[0]["rmse"], metrics["ate_rmse_m"]);
  EXPECT_EQ(rows[0]["count"], metrics["matched_poses"]);
  EXPECT_EQ(rows[1]["rmse"], metrics["rpe"]["rmse_m"]);
  // evo's figure for fr2_desk with -a, and Sim(3) fitting at least as well.
  EXPECT_NEAR(rows[2]["rmse"].get<double>(), 0.008119, 0.5e-6);
  EXPECT_EQ(rows[2]["count"].get<int>(), 2174);
  EXPECT_LT(rows[3]["rmse"].get<double>(), rows[2]["rmse"].get<double>());
  EXPECT_NE(rows[4]["metric"].get<std::string>().find("delta 1 m"), std::string::npos);
  // Each file's statistics as saved.
  const auto saved = nlohmann::json::parse(read_file(sim3));
  for (const char* key : {"rmse", "mean", "median", "std", "min", "max"})
    EXPECT_EQ(rows[4][key], saved["rpe"][key]) << key;

  const CliResult table = run_wisp("results " + run_dir + " " + se3);
  ASSERT_EQ(table.exit_code, 0) << table.output;
  EXPECT_NE(table.output.find("| file | metric | rmse | mean | median | std | min | max | count |"),
            std::string::npos)
      << table.output;
  EXPECT_NE(table.output.find("| ATE trans_part (m), se3 | 0.008119 |"), std::string::npos)
      << table.output;
}

TEST(EvalE2E, SavePlotWritesTheTrajectoryColouredByErrorAndTheErrorsOverTime) {
  const std::string ref = traj_file("fr2_desk_groundtruth.txt"), est = traj_file("fr2_desk_ORB.txt");
  if (!std::filesystem::exists(est)) GTEST_SKIP() << "real data not found at " << est;
  TempDir dir;
  const CliResult r = run_wisp("eval --ref " + ref + " --est " + est +
                               " -a -r angle_deg --delta 1 --delta_unit m --save_plot " +
                               dir.file("plots"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"trajectory.svg", "ate.svg", "rpe.svg"}) {
    const std::string svg = read_file(dir.file(std::string("plots/") + f));
    EXPECT_EQ(svg.rfind("<svg", 0), 0u) << f;
    EXPECT_NE(svg.find("[deg]"), std::string::npos) << f;  // the pose relation's unit
  }
  EXPECT_NE(read_file(dir.file("plots/trajectory.svg")).find("aligned: se3"), std::string::npos);
  const CliResult no_rpe = run_wisp("eval --ref " + ref + " --est " + est + " --save_plot " +
                                    dir.file("plain"));
  ASSERT_EQ(no_rpe.exit_code, 0) << no_rpe.output;
  EXPECT_FALSE(std::filesystem::exists(dir.file("plain/rpe.svg")));
}

TEST(ResultsE2E, FilesThatAreNotResultsAreDataErrors) {
  TempDir dir;
  const CliResult missing = run_wisp("results " + dir.file("none.json"));
  EXPECT_EQ(missing.exit_code, 3);
  EXPECT_NE(missing.output.find(dir.file("none.json")), std::string::npos) << missing.output;
  const CliResult text = run_wisp("results " + dir.write("a.json", "not json"));
  EXPECT_EQ(text.exit_code, 3);
  EXPECT_NE(text.output.find("expected JSON"), std::string::npos) << text.output;
  const CliResult other = run_wisp("results " + dir.write("b.json", "{\"x\": 1}"));
  EXPECT_EQ(other.exit_code, 3);
  EXPECT_NE(other.output.find("found neither"), std::string::npos) << other.output;
  EXPECT_EQ(run_wisp("results").exit_code, 2);
  EXPECT_EQ(run_wisp("results --bogus x").exit_code, 2);
}

}  // namespace
}  // namespace wisp::test
