// The `wisp` command's other subcommands and its usage errors.
#include <gtest/gtest.h>

#include <set>

#include <nlohmann/json.hpp>

#include "wisp/version.hpp"
#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

TEST(CliE2E, VersionPrintsVersionAndApi) {
  const CliResult r = run_wisp("--version");
  EXPECT_EQ(r.exit_code, 0);
  EXPECT_NE(r.output.find(WISP_VERSION_STRING), std::string::npos) << r.output;
}

TEST(CliE2E, NoArgumentsIsAUsageError) {
  const CliResult r = run_wisp("");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("usage: wisp"), std::string::npos);
}

TEST(CliE2E, UnknownCommandIsAUsageError) {
  const CliResult r = run_wisp("frobnicate");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.output.find("unknown command 'frobnicate'"), std::string::npos) << r.output;
}

TEST(CliE2E, RunWithoutConfigIsAUsageError) {
  const CliResult r = run_wisp("run");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  const CliResult bad = run_wisp("run config/sim_range.yaml --bogus");
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--bogus"), std::string::npos) << bad.output;
}

TEST(CliE2E, PluginsJsonListsTheShippedPlugins) {
  const CliResult r = run_wisp("plugins --json 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto j = nlohmann::json::parse(r.output);
  std::set<std::string> names;
  for (const auto& p : j.at("plugins")) names.insert(p.at("name").get<std::string>());
  for (const char* n : {"graph", "sim", "odometry", "ranging"}) EXPECT_TRUE(names.count(n)) << n;
}

TEST(CliE2E, ConfigExplainPrintsEveryKeyOfAPlugin) {
  const CliResult r = run_wisp("config explain sim");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  for (const char* k : {"robot.speed_mps", "range.sigma_m", "beacons.count", "m/s"})
    EXPECT_NE(r.output.find(k), std::string::npos) << k << "\n" << r.output;
  const CliResult graph = run_wisp("config explain graph");
  EXPECT_EQ(graph.exit_code, 0) << graph.output;
  EXPECT_NE(graph.output.find("mode"), std::string::npos);
  const CliResult missing = run_wisp("config explain nosuch");
  EXPECT_EQ(missing.exit_code, 4) << missing.output;
}

TEST(CliE2E, ConfigShowAppliesOverrides) {
  const CliResult r = run_wisp("config show config/sim_range.yaml --set run.seed=99");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("seed: 99"), std::string::npos) << r.output;
}

TEST(CliE2E, EvalOfAMissingFileIsAnInputDataError) {
  const CliResult r = run_wisp("eval --ref /nonexistent/ref.txt --est /nonexistent/est.txt");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("/nonexistent/ref.txt"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace wisp::test
