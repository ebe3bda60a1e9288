// `wisp compare`: variants x seeds on identical input, with the table's contents asserted.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

std::string tiny_compare(const TempDir& dir) {
  return dir.write("cmp.yaml", std::string("base: ") + WISP_SOURCE_DIR +
                                   "/config/sim_range.yaml\n"
                                   "seeds: [1, 2]\n"
                                   "variants:\n"
                                   "  - {name: graph, set: [\"sources.0.robot.laps=1\"]}\n"
                                   "  - {name: ekf, set: [\"sources.0.robot.laps=1\", "
                                   "\"estimator={type: ekf}\"]}\n");
}

// Drops the wall-clock fields, the only ones allowed to differ between two identical runs.
nlohmann::json without_timing(nlohmann::json j) {
  for (auto& v : j["variants"]) {
    for (const char* k : {"step_ms_median", "runtime_s"}) {
      v["mean"].erase(k);
      v["std"].erase(k);
      for (auto& r : v["runs"]) r.erase(k);
    }
  }
  return j;
}

TEST(CompareE2E, TwoVariantsTwoSeedsTabulatedWithRatios) {
  TempDir dir;
  const CliResult r =
      run_wisp("compare " + tiny_compare(dir) + " --quiet --output " + dir.file("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(read_file(dir.file("out/compare.json")));
  ASSERT_EQ(j.at("variants").size(), 2u);
  EXPECT_EQ(j["variants"][0]["name"], "graph");
  EXPECT_EQ(j["variants"][1]["name"], "ekf");
  for (const auto& v : j["variants"]) {
    ASSERT_EQ(v.at("runs").size(), 2u);
    EXPECT_EQ(v["runs"][0]["seed"], 1);
    EXPECT_EQ(v["runs"][1]["seed"], 2);
  }
  const double graph = j["variants"][0]["mean"]["ate_rmse_m"].get<double>();
  const double ekf = j["variants"][1]["mean"]["ate_rmse_m"].get<double>();
  EXPECT_DOUBLE_EQ(j["variants"][0]["rmse_ratio_to_first"].get<double>(), 1.0);
  EXPECT_NEAR(j["variants"][1]["rmse_ratio_to_first"].get<double>(), ekf / graph, 1e-12);
  // The paper's direction on this problem: the graph backend is the more accurate.
  EXPECT_LT(graph, ekf);
  // Each run's mean is the mean of its seeds.
  const double s1 = j["variants"][0]["runs"][0]["ate_rmse_m"].get<double>();
  const double s2 = j["variants"][0]["runs"][1]["ate_rmse_m"].get<double>();
  EXPECT_NEAR(graph, 0.5 * (s1 + s2), 1e-12);
  // The per-run outputs are the ordinary run outputs.
  const auto m = nlohmann::json::parse(read_file(dir.file("out/graph/seed_2/metrics.json")));
  EXPECT_DOUBLE_EQ(m.at("ate_rmse_m").get<double>(), s2);
  const std::string md = read_file(dir.file("out/compare.md"));
  EXPECT_NE(md.find("| graph | "), std::string::npos) << md;
  EXPECT_NE(md.find("| ekf | "), std::string::npos) << md;
  EXPECT_NE(md.find("RMSE / graph"), std::string::npos) << md;
  for (const char* f : {"trajectories.svg", "error.svg", "error_cdf.svg"})
    EXPECT_NE(read_file(dir.file(std::string("out/") + f)).find("<svg"), std::string::npos) << f;
}

TEST(CompareE2E, SameCompareTwiceGivesTheSameNumbers) {
  TempDir dir;
  const std::string cfg = tiny_compare(dir);
  ASSERT_EQ(run_wisp("compare " + cfg + " --quiet --jobs 2 --output " + dir.file("a")).exit_code, 0);
  ASSERT_EQ(run_wisp("compare " + cfg + " --quiet --jobs 1 --output " + dir.file("b")).exit_code, 0);
  EXPECT_EQ(without_timing(nlohmann::json::parse(read_file(dir.file("a/compare.json")))),
            without_timing(nlohmann::json::parse(read_file(dir.file("b/compare.json")))));
  EXPECT_EQ(read_file(dir.file("a/ekf/seed_1/trajectory.tum")),
            read_file(dir.file("b/ekf/seed_1/trajectory.tum")));
}

TEST(CompareE2E, ABadVariantFailsBeforeAnyRunWithItsName) {
  TempDir dir;
  const std::string cfg = dir.write(
      "bad.yaml", std::string("base: ") + WISP_SOURCE_DIR +
                      "/config/sim_range.yaml\nvariants:\n  - {name: ok}\n"
                      "  - {name: broken, set: [\"estimator.mode=sideways\"]}\n");
  const CliResult r = run_wisp("compare " + cfg + " --quiet --output " + dir.file("out"));
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("variant 'broken'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("sideways"), std::string::npos) << r.output;
}

TEST(CompareE2E, AVariantNameThatIsNotAFolderNameIsRefusedWithItsLine) {
  TempDir dir;
  for (const char* name : {"../escape", "a/b", "logs", "''"}) {
    const std::string cfg = dir.write(
        "bad.yaml", std::string("base: ") + WISP_SOURCE_DIR +
                        "/config/sim_range.yaml\nvariants:\n  - {name: ok}\n  - {name: " + name +
                        "}\n");
    const CliResult r = run_wisp("compare " + cfg + " --quiet --output " + dir.file("out"));
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.output;
    EXPECT_NE(r.output.find("bad.yaml:4"), std::string::npos) << name << ": " << r.output;
    EXPECT_FALSE(std::filesystem::exists(dir.file("escape"))) << name;
  }
}

}  // namespace
}  // namespace wisp::test
