// The `wisp` command's other subcommands and its usage errors.
#include <gtest/gtest.h>

#include <sstream>

#include <string>
#include <utility>
#include <vector>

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

TEST(CliE2E, AMistypedCommandIsAnsweredWithTheClosestOne) {
  for (const auto& [typo, meant] : {std::pair<const char*, const char*>{"runn", "run"},
                                    {"compar", "compare"},
                                    {"plugin", "plugins"}}) {
    const CliResult r = run_wisp(std::string(typo) + " x");
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_NE(r.output.find("did you mean '" + std::string(meant) + "'?"), std::string::npos)
        << r.output;
  }
  // Nothing close: no suggestion.
  EXPECT_EQ(run_wisp("frobnicate").output.find("did you mean"), std::string::npos);
}

TEST(CliE2E, EveryCommandExplainsItselfWithHelp) {
  // Every command and subcommand exits 0 on --help and names each option its parser takes
  // (the lists below are the parsers' flags; a flag added without its help line fails here).
  const std::vector<std::pair<std::string, std::vector<std::string>>> expected = {
      {"run --help",
       {"--set key=value", "--output DIR", "--force", "--plugin-path DIR", "--quiet", "exit codes"}},
      {"compare --help",
       {"--set key=value", "--output DIR", "--jobs N", "--executor", "--partition P", "--time T",
        "--cpus-per-task N", "--sbatch-arg ARG", "--collect DIR", "--plugin-path DIR", "--quiet"}},
      {"simulate --help", {"--output DIR", "--set key=value", "--source N", "--plugin-path DIR"}},
      {"plugins --help", {"--plugin-path", "--json", "WISP_PLUGIN_PATH"}},
      {"config --help", {"explain PLUGIN", "show CONFIG", "--markdown", "--set", "--plugin-path"}},
      {"config explain --help", {"explain PLUGIN", "--markdown", "--plugin-path"}},
      {"config show --help", {"show CONFIG", "--set", "--plugin-path"}},
      {"codec --help", {"--codec NAME", "--set", "--width W", "--height H", "--format",
                        "--depth-unit", "--frames N", "--json", "--plugin-path DIR"}},
      {"codec encode --help", {"--codec NAME"}},
      {"codec decode --help", {"--codec NAME"}},
      {"codec bench --help", {"--frames N"}},
      {"stream --help", {"usage: wisp stream"}},
      {"eval --help",
       {"--ref FILE", "--est FILE", "--format", "--ref-topic", "--est-topic", "-a, --align",
        "-s, --correct_scale", "--align_origin", "--align none|se3|sim3|scale|origin|se2|sim2",
        "--n_to_align N", "--t_max_diff S", "--max-diff S", "--t_offset S", "-r, --pose_relation", "--rpe ",
        "--delta D", "--rpe-delta D", "--delta_unit f|m|d|r|s", "--rpe-unit U", "--all_pairs",
        "--delta_tol T", "--kitti_segments", "--save_aligned FILE", "--save_results FILE", "--save_plot DIR", "--json", "--help"}},
      {"results --help", {"FILE", "metrics.json", "--json", "--help"}}};
  for (const auto& [args, parts] : expected) {
    const CliResult r = run_wisp(args);
    EXPECT_EQ(r.exit_code, 0) << args << ": " << r.output;
    for (const auto& part : parts)
      EXPECT_NE(r.output.find(part), std::string::npos) << args << " lacks '" << part << "'";
  }
}

TEST(CliE2E, PluginPathReachesEveryCommandThatLoadsPlugins) {
  // The fixture plugins live outside the default search path; --plugin-path finds them.
  const std::string dir = WISP_TEST_PLUGIN_DIR;
  const CliResult without = run_wisp("config explain xor_codec");
  EXPECT_EQ(without.exit_code, 4) << without.output;
  const CliResult with = run_wisp("config explain xor_codec --plugin-path " + dir);
  EXPECT_EQ(with.exit_code, 0) << with.output;
  const CliResult missing = run_wisp("run config/sim_range.yaml --plugin-path /nonexistent/dir");
  EXPECT_EQ(missing.exit_code, 2) << missing.output;
  EXPECT_NE(missing.output.find("--plugin-path /nonexistent/dir: not a folder"), std::string::npos)
      << missing.output;
}

TEST(CliE2E, ConfigExplainWrapsDocsForAnEightyColumnTerminal) {
  const CliResult r = run_wisp("config explain vision_orb");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::istringstream lines(r.output);
  std::string line;
  size_t doc_lines = 0;
  while (std::getline(lines, line)) {
    if (line.rfind("      ", 0) != 0) continue;  // a doc line (the key rows carry no prose)
    ++doc_lines;
    EXPECT_LE(line.size(), 80u) << line;
  }
  EXPECT_GT(doc_lines, 20u);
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

TEST(CliE2E, AnEmptyOutputFolderIsAUsageError) {
  for (const std::string flag : {"--output ''", "-o ''", "--output="}) {
    const CliResult r = run_wisp("run config/sim_range.yaml --quiet " + flag);
    EXPECT_EQ(r.exit_code, 2) << flag << ": " << r.output;
    EXPECT_NE(r.output.find(": expected a folder, found an empty value"), std::string::npos)
        << flag << ": " << r.output;
  }
}

}  // namespace
}  // namespace wisp::test
