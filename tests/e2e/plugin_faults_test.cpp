// Broken libraries in the plugin search path (tests/plugins/fixtures/hostile and a text file
// named like a plugin) are reported by file, as warnings in listings and exit 4 when asked for.
#include <gtest/gtest.h>

#include <sys/stat.h>

#include <string>

#include <nlohmann/json.hpp>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

const std::string kHostile = std::string(WISP_TEST_PLUGIN_DIR) + "/hostile";

bool has(const CliResult& r, const std::string& part) {
  return r.output.find(part) != std::string::npos;
}

TEST(PluginFaultsE2E, ListingWarnsAboutEachBrokenLibraryAndKeepsTheRest) {
  const CliResult r = run_wisp("plugins --plugin-path " + kHostile);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r, "wisp_plugin_null_descriptor.so: the plugin's descriptor function returned null"))
      << r.output;
  EXPECT_TRUE(has(r, "wisp_plugin_null_fields.so: the plugin's descriptor is incomplete"))
      << r.output;
  EXPECT_TRUE(has(r, "wisp_plugin_null_name.so: the plugin's descriptor is incomplete"))
      << r.output;
  EXPECT_TRUE(has(r, "wisp_plugin_bad_kind.so: the plugin's descriptor has kind 42")) << r.output;
  EXPECT_TRUE(has(r, "wisp_plugin_null_symbol.so: the plugin's symbol 'wisp_plugin_descriptor' "
                     "is null"))
      << r.output;
  EXPECT_TRUE(has(r, "wisp_plugin_bad_name.so: the plugin's name starts with '.', expected a "
                     "letter"))
      << r.output;
  EXPECT_TRUE(has(r, "wisp_plugin_wild_create.so: the plugin's descriptor has a create function "
                     "that lies in no loaded library"))
      << r.output;
  EXPECT_FALSE(has(r, "\x1b")) << r.output;  // the bad name's escape is never printed
  EXPECT_TRUE(has(r, "sim ")) << r.output;  // the good plugins are still listed
}

TEST(PluginFaultsE2E, JsonListingCarriesTheErrors) {
  const CliResult r = run_wisp("plugins --json --plugin-path " + kHostile + " 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_TRUE(has(r, "\"errors\"")) << r.output;
  EXPECT_TRUE(has(r, "wisp_plugin_null_descriptor.so")) << r.output;
}

TEST(PluginFaultsE2E, JsonListingOfAFileNameThatIsNotUtf8) {
  TempDir dir;
  dir.write("wisp_plugin_\xff.so", "text, not a library\n");
  const CliResult r = run_wisp("plugins --json --plugin-path " + dir.str() + " 2>/dev/null");
  ASSERT_EQ(r.exit_code, 0) << r.output;  // was 1: "internal error: [json.exception...316]"
  const nlohmann::json j = nlohmann::json::parse(r.output);
  ASSERT_EQ(j.at("errors").size(), 1u) << r.output;
  // The byte 0xFF is written as U+FFFD.
  EXPECT_NE(j["errors"][0].get<std::string>().find(
                "wisp_plugin_\xef\xbf\xbd.so: cannot load shared library: not a shared library"),
            std::string::npos)
      << r.output;
}

TEST(PluginFaultsE2E, ExplainingABrokenPluginNamesItsFile) {
  const CliResult r = run_wisp("config explain null_descriptor --plugin-path " + kHostile);
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_TRUE(has(r, "wisp_plugin_null_descriptor.so: the plugin's descriptor function returned null"))
      << r.output;
}

TEST(PluginFaultsE2E, ExplainingAnotherPluginIgnoresTheBrokenOnes) {
  const CliResult r = run_wisp("config explain sim --plugin-path " + kHostile);
  EXPECT_EQ(r.exit_code, 0) << r.output;
}

TEST(PluginFaultsE2E, RunOfABrokenPluginIsAPluginLoadError) {
  const CliResult r = run_wisp("run config/sim_range.yaml --plugin-path " + kHostile +
                               " --set estimator.type=null_fields");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_TRUE(has(r, "wisp_plugin_null_fields.so: the plugin's descriptor is incomplete"))
      << r.output;
}

TEST(PluginFaultsE2E, MistypedNameWithBrokenLibrariesAroundIsNotFoundNotACrash) {
  // The near-miss suggestion loads every library in the path, the broken ones included.
  const CliResult r = run_wisp("run config/sim_range.yaml --plugin-path " + kHostile +
                               " --set estimator.type=grapf");
  EXPECT_EQ(r.exit_code, 4) << r.output;
  EXPECT_TRUE(has(r, "plugin 'grapf' (estimator) not found")) << r.output;
}

TEST(PluginFaultsE2E, TextFileNamedLikeAPluginIsNotASharedLibrary) {
  TempDir dir;
  dir.write("wisp_plugin_fake.so", "this is text, not a library\n");
  const CliResult list = run_wisp("plugins --plugin-path " + dir.str());
  EXPECT_EQ(list.exit_code, 0) << list.output;
  EXPECT_TRUE(has(list, dir.file("wisp_plugin_fake.so") +
                            ": cannot load shared library: not a shared library"))
      << list.output;
  EXPECT_FALSE(has(list, "Bad file descriptor")) << list.output;
  const CliResult run = run_wisp("run config/sim_range.yaml --plugin-path " + dir.str() +
                                 " --set estimator.type=fake");
  EXPECT_EQ(run.exit_code, 4) << run.output;
  EXPECT_TRUE(has(run, "wisp_plugin_fake.so: cannot load shared library: not a shared library"))
      << run.output;
}

TEST(PluginFaultsE2E, AFifoNamedLikeAPluginIsReportedNotWaitedOn) {
  TempDir dir;
  const std::string fifo = dir.file("wisp_plugin_pipe.so");
  ASSERT_EQ(::mkfifo(fifo.c_str(), 0600), 0);
  // timeout: dlopen on the FIFO used to block until a writer came, i.e. forever (exit 124).
  const std::string wisp = "cd " + shell_quote(WISP_SOURCE_DIR) + " && timeout 60 " +
                           shell_quote(WISP_EXE);
  const CliResult list = run_shell(wisp + " plugins --plugin-path " + dir.str());
  EXPECT_EQ(list.exit_code, 0) << list.output;
  EXPECT_TRUE(has(list, fifo + ": expected a regular file, found a FIFO (named pipe) (a plugin "
                               "library)"))
      << list.output;
  // A mistyped name loads every library in the path for its near-miss suggestion.
  const CliResult run = run_shell(wisp + " run config/sim_range.yaml --quiet --plugin-path " +
                                  dir.str() + " --set estimator.type=grapf --output " +
                                  dir.file("out"));
  EXPECT_EQ(run.exit_code, 4) << run.output;
  EXPECT_TRUE(has(run, "plugin 'grapf' (estimator) not found")) << run.output;
}

}  // namespace
}  // namespace wisp::test
