// The particle filter on the simulated corridor (config/pf_sim_corridor.yaml): odometry and
// every scan's RSSI on the true AP map, from a uniform start; against the graph on the same
// input, and reproduced byte for byte.
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

const char* const kGraph =
    "--set 'estimator={type: graph, pose: se2, map: {file: MAP}, ap_height_m: 2.0, prior: "
    "{sigma_xy_m: 1000, sigma_theta_rad: 10}, loss: {rssi: {kind: cauchy, scale: 3}}}'";

std::string with_map(std::string args, const std::string& map) {
  const size_t at = args.find("MAP");
  return at == std::string::npos ? args : args.replace(at, 3, map);
}

TEST(PfSimE2E, ConvergesFromAUniformStartWithinTheFirstLapAndTracksAsWellAsTheGraph) {
  TempDir data, pf, pf_again, graph;
  ASSERT_EQ(run_wisp("simulate config/pf_sim_corridor.yaml --output " + data.str()).exit_code, 0);
  const std::string map = data.file("aps.csv");
  const std::string set_map = " --set estimator.map.file=" + map;
  CliResult r = run_wisp("run config/pf_sim_corridor.yaml --quiet --output " + pf.str() + set_map);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  r = run_wisp("run config/pf_sim_corridor.yaml --quiet --output " + graph.str() + " " +
               with_map(kGraph, map));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = nlohmann::json::parse(read_file(pf.file("metrics.json")));
  const auto g = nlohmann::json::parse(read_file(graph.file("metrics.json")));
  const auto& e = m.at("estimator");
  // A lap is 84.4 m at 0.6 m/s: 141 s. Measured: converged (95 % radius <= 5 m) at the first
  // scan, 0.3 s; the median radius after it 0.64 m.
  EXPECT_LE(e.at("converged_at_s").get<double>(), 141.0);
  EXPECT_LE(e.at("radius_median_after_convergence_m").get<double>(), 5.0);
  EXPECT_EQ(e.at("reinitialisations").get<double>(), 0);
  // Measured: pf 0.64 m RMSE, graph 1.62 m on the same measurements.
  const double pf_rmse = m.at("ate_rmse_m").get<double>(), graph_rmse = g.at("ate_rmse_m").get<double>();
  EXPECT_LE(pf_rmse, 1.2 * graph_rmse);
  EXPECT_LT(pf_rmse, 1.5);
  // Same config, same seed: the same trajectory, byte for byte.
  r = run_wisp("run config/pf_sim_corridor.yaml --quiet --output " + pf_again.str() + set_map);
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_file(pf.file("trajectory.tum")), read_file(pf_again.file("trajectory.tum")));
}

}  // namespace
}  // namespace wisp::test
