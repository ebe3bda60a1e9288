// report.html and compare.html as a reader sees them: opened in headless Chromium
// (tests/browser/check_report.sh), the page loads without a console message and every plot the
// run wrote is on the page with a non-zero rendered size. Skipped, with the reason, where
// Chromium cannot start.
#include <gtest/gtest.h>

#include <filesystem>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

namespace fs = std::filesystem;

size_t svg_files(const std::string& dir) {
  size_t n = 0;
  for (const auto& entry : fs::directory_iterator(dir)) n += entry.path().extension() == ".svg";
  return n;
}

CliResult check_in_browser(const std::string& html, size_t expected_plots) {
  return run_shell(shell_quote(std::string(WISP_SOURCE_DIR) + "/tests/browser/check_report.sh") +
                   " " + shell_quote(html) + " " + std::to_string(expected_plots));
}

// Replaces the first inline plot of `html` with one that has no size.
std::string with_a_plot_broken(std::string html) {
  const size_t figure = html.find("<figure class=\"plot\"");
  const size_t start = html.find("<svg", figure);
  const size_t end = html.find("</svg>", start);
  return html.replace(start, end + 6 - start, "<svg width=\"0\" height=\"0\"></svg>");
}

TEST(ReportBrowserE2E, RunReportShowsEveryPlotTheRunWroteAndABrokenPlotFails) {
  TempDir dir;
  const CliResult run = run_wisp("run config/sim_range.yaml --set sources.0.robot.laps=1 --quiet "
                                 "--output " + dir.file("run"));
  ASSERT_EQ(run.exit_code, 0) << run.output;
  const size_t plots = svg_files(dir.file("run"));
  ASSERT_GE(plots, 4u);
  const CliResult ok = check_in_browser(dir.file("run/report.html"), plots);
  if (ok.exit_code == 77) GTEST_SKIP() << "Chromium cannot start here: " << ok.output;
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  EXPECT_NE(ok.output.find("plot trajectory.svg"), std::string::npos) << ok.output;

  const std::string broken =
      dir.write("broken.html", with_a_plot_broken(read_file(dir.file("run/report.html"))));
  const CliResult bad = check_in_browser(broken, plots);
  EXPECT_EQ(bad.exit_code, 1) << bad.output;
  EXPECT_NE(bad.output.find("FAIL: trajectory.svg did not render"), std::string::npos) << bad.output;
}

TEST(ReportBrowserE2E, CompareReportShowsItsThreePlots) {
  TempDir dir;
  const std::string cfg =
      dir.write("cmp.yaml", std::string("base: ") + WISP_SOURCE_DIR +
                                "/config/sim_range.yaml\nseeds: [1]\nvariants:\n"
                                "  - {name: graph, set: [\"sources.0.robot.laps=1\"]}\n"
                                "  - {name: ekf, set: [\"sources.0.robot.laps=1\", "
                                "\"estimator={type: ekf}\"]}\n");
  ASSERT_EQ(run_wisp("compare " + cfg + " --quiet --output " + dir.file("out")).exit_code, 0);
  const CliResult ok = check_in_browser(dir.file("out/compare.html"), 3);
  if (ok.exit_code == 77) GTEST_SKIP() << "Chromium cannot start here: " << ok.output;
  EXPECT_EQ(ok.exit_code, 0) << ok.output;
  // The page says what compare.md says.
  const std::string html = read_file(dir.file("out/compare.html"));
  EXPECT_NE(html.find("<td>ekf</td>"), std::string::npos);
  EXPECT_NE(html.find("RMSE / graph"), std::string::npos);
}

}  // namespace
}  // namespace wisp::test
