// The GP radio map on the simulator, where the truth is known: the corridor world of
// config/pf_sim_corridor.yaml driven 4 laps, laps 1-2 the survey and laps 3-4 held out (two
// wifi_csv sources over the simulator's own export). Issue 18's bar: the calibrated 95 %
// ellipses hold 90-98 % of the errors; and the GP beats WKNN and the log-distance cone there.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <vector>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

std::vector<std::string> lines_of(const std::string& text) {
  std::vector<std::string> out;
  std::istringstream in(text);
  for (std::string l; std::getline(in, l);) out.push_back(l);
  return out;
}

// Writes the lines of `file` before / from `split_s` (first field, separated by `sep`) to two
// files, each with the header lines (`#`, or the first line when `header_line`).
void split_file(const std::string& file, char sep, bool header_line, double split_s,
                const std::string& before, const std::string& after) {
  std::ofstream a(before), b(after);
  bool first = true;
  for (const std::string& l : lines_of(read_file(file))) {
    if (l.empty()) continue;
    if (l[0] == '#' || (header_line && first)) {
      a << l << '\n';
      b << l << '\n';
    } else {
      const double t = std::stod(l.substr(0, l.find(sep)));
      (t < split_s ? a : b) << l << '\n';
    }
    first = false;
  }
}

struct Scored {
  double rmse = 0, inside = 0;
  int n = 0;
};

Scored score(const std::string& estimates, int x_col, int cov_col) {
  Scored s;
  double ss = 0;
  int in = 0;
  const auto lines = lines_of(read_file(estimates));
  for (size_t i = 1; i < lines.size(); ++i) {
    std::vector<std::string> f;
    std::stringstream row(lines[i]);
    for (std::string v; std::getline(row, v, ',');) f.push_back(v);
    f.resize(17);
    if (f[x_col].empty() || f[9].empty() || f[cov_col].empty()) continue;
    const double dx = std::stod(f[x_col]) - std::stod(f[9]);
    const double dy = std::stod(f[x_col + 1]) - std::stod(f[10]);
    const double a = std::stod(f[cov_col]), b = std::stod(f[cov_col + 1]),
                 c = std::stod(f[cov_col + 2]);
    in += (c * dx * dx - 2 * b * dx * dy + a * dy * dy) / (a * c - b * b) <= 5.991 ? 1 : 0;
    ss += dx * dx + dy * dy;
    ++s.n;
  }
  s.rmse = s.n ? std::sqrt(ss / s.n) : 0;
  s.inside = s.n ? static_cast<double>(in) / s.n : 0;
  return s;
}

TEST(WifiGpSimE2E, CalibratedEllipsesHoldNinetyToNinetyEightPercentOfHeldOutErrors) {
  TempDir data, work, out;
  const CliResult sim = run_wisp("simulate config/pf_sim_corridor.yaml --output " + data.str() +
                                 " --set sources.0.robot.laps=4");
  ASSERT_EQ(sim.exit_code, 0) << sim.output;
  // Split at half the ground truth's span: laps 1-2 and laps 3-4.
  const auto gt = lines_of(read_file(data.file("groundtruth.txt")));
  const double end = std::stod(gt.back().substr(0, gt.back().find(' ')));
  const double half = end / 2;
  split_file(data.file("wifi.csv"), ',', true, half, work.file("wifi_map.csv"),
             work.file("wifi_test.csv"));
  split_file(data.file("groundtruth.txt"), ' ', false, half, work.file("gt_map.txt"),
             work.file("gt_test.txt"));
  const std::string estimates = work.file("estimates.csv");
  const std::string config = work.write("gp_sim.yaml", R"(run: {name: gp_sim, seed: 1}
sources:
  - {type: wifi_csv, path: )" + work.file("wifi_map.csv") + ", groundtruth: " +
      work.file("gt_map.txt") + R"(, role: map}
  - {type: wifi_csv, name: held_out, stream_prefix: t_, role: test, path: )" +
      work.file("wifi_test.csv") + ", groundtruth: " + work.file("gt_test.txt") + R"(}
sensors:
  - type: wifi_rssi
    inputs: [wifi, survey_pose, t_wifi, t_groundtruth]
    truth_stream: t_groundtruth
    rssi_threshold_dbm: -90
    model: {kind: gp, ap_height_m: 2.0}
    tracking: {calibrate: true}
    estimates_file: )" + estimates + R"(
estimator: {type: graph, pose: se2}
evaluation: {align: none}
outputs: {plots: false}
)");
  const CliResult r = run_wisp("run " + config + " --quiet --output " + out.str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const Scored gp = score(estimates, 1, 11), wknn = score(estimates, 5, 14);
  ASSERT_GT(gp.n, 250);
  EXPECT_GE(gp.inside, 0.90) << "GP RMSE " << gp.rmse << " m";
  EXPECT_LE(gp.inside, 0.98) << "GP RMSE " << gp.rmse << " m";
  EXPECT_LT(gp.rmse, 0.6 * wknn.rmse) << "GP " << gp.rmse << " m, WKNN " << wknn.rmse << " m";
  const auto m = nlohmann::json::parse(read_file(out.file("metrics.json")));
  const auto& s = m.at("sensors").at("wifi_rssi");
  // The marginal likelihood finds the simulator's reading noise (it draws 2 dB).
  EXPECT_EQ(s.at("gp.noise_sigma_db").get<double>(), 2.0);
}

}  // namespace
}  // namespace wisp::test
