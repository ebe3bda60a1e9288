// `wisp run` on a dataset with a malformed file: exit code 3 and the file:line in the output.
#include <gtest/gtest.h>

#include <filesystem>

#include "e2e/wisp_cli.hpp"

namespace wisp::test {
namespace {

CliResult run_on(const TempDir& dir, const std::string& source_yaml) {
  dir.write("run.yaml", "run: {name: bad_data, seed: 1}\nsources:\n" + source_yaml +
                            "estimator: {type: graph}\n");
  return run_wisp("run " + shell_quote(dir.file("run.yaml")) + " --output " +
                  shell_quote(dir.file("out")) + " --quiet");
}

TEST(DatasetsE2e, MalformedWifiCsvExitsWith3AndNamesFileLine) {
  TempDir dir;
  dir.write("log.csv", "t,bssid,rssi_dbm,freq_mhz\n1,aa:00:00:00:00:01,-50,2412\n2,aa:00:00:00:00:01,loud,2412\n");
  // A relative path: it resolves against the YAML file's folder.
  const CliResult r = run_on(dir, "  - type: wifi_csv\n    path: log.csv\n");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find(dir.file("log.csv") + ":3: column 3 (rssi_dbm): expected a number, "
                                                "found 'loud'"),
            std::string::npos)
      << r.output;
}

TEST(DatasetsE2e, TruncatedIlcWalkExitsWith3AndNamesFileLine) {
  TempDir dir;
  std::filesystem::create_directories(dir.file("walks"));
  dir.write("walks/w.txt", "1000\tTYPE_WAYPOINT\t0\t0\n2000\tTYPE_WIFI\tnet\taa:bb");
  const CliResult r = run_on(dir, "  - type: ilc\n    path: walks\n");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find(dir.file("walks/w.txt") + ":2: expected 7 fields"), std::string::npos)
      << r.output;
}

TEST(DatasetsE2e, MissingHerolabFileExitsWith3AndNamesThePath) {
  TempDir dir;
  const CliResult r = run_on(dir, "  - type: herolab\n    file: Dataset9.datalog\n");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find(dir.file("Dataset9.datalog") + ": cannot open"), std::string::npos)
      << r.output;
}

TEST(DatasetsE2e, EmptyHerolabFileExitsWith3) {
  // Raised in the plugin's own code (not in core's TextReader): must survive the unwinding.
  TempDir dir;
  dir.write("Dataset1.datalog", "");
  const CliResult r = run_on(dir, "  - type: herolab\n    file: Dataset1.datalog\n");
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find(dir.file("Dataset1.datalog") + ": empty file"), std::string::npos)
      << r.output;
}

}  // namespace
}  // namespace wisp::test
