// The simulator's radio: with shadowing and walls off, a least-squares fit of RSSI against
// log-distance over many readings recovers the configured P(d0), η and noise σ; walls
// attenuate per crossing; shadowing adds spatially correlated spread.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>

#include "loader.hpp"
#include "sim_test_support.hpp"
#include "wisp/source.hpp"

namespace wisp {
namespace {

using test::make_sim;

namespace fs = std::filesystem;

class TempWorld {
 public:
  explicit TempWorld(const std::string& text) {
    path_ = fs::temp_directory_path() /
            ("wisp_sim_radio_" + std::to_string(::getpid()) + "_" + std::to_string(counter_++) + ".yaml");
    std::ofstream(path_) << text;
  }
  ~TempWorld() { fs::remove(path_); }
  std::string str() const { return path_.string(); }

 private:
  static inline int counter_ = 0;
  fs::path path_;
};

struct Reading {
  double d, rssi;
  Eigen::Vector2d p;
};

// Drives a 40 m x 20 m loop past the AP at (5, -3) and pairs each reading with the true
// distance (latency 0: a scan's pose is the ground truth at its time).
std::vector<Reading> collect(const std::string& world, const std::string& wifi,
                             uint64_t seed = 1) {
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  auto sim = make_sim(loader,
                      "world: {file: " + world + ", waypoints: [[-10, -5], [30, -5], [30, 15], "
                      "[-10, 15]]}\nrobot: {speed_mps: 2, laps: 3}\nrange: {enabled: false}\n"
                      "wifi: {enabled: true, rate_hz: 10, latency_s: 0, scan_drop: 0, "
                      "reading_drop: 0, antenna_height_m: 0.5, " + wifi + "}\n",
                      seed);
  std::map<long, Eigen::Vector2d> truth;
  std::vector<std::pair<long, WifiScan>> scans;
  while (auto s = sim->next()) {
    const long key = std::lround(s->t * 1000);  // ms: scan and ground-truth times coincide
    if (const auto* g = s->as<GroundTruthSample>()) truth[key] = g->pose.t.head<2>();
    if (const auto* w = s->as<WifiScan>()) scans.emplace_back(key, *w);
  }
  std::vector<Reading> out;
  for (const auto& [key, scan] : scans) {
    EXPECT_TRUE(truth.count(key)) << key;
    const Eigen::Vector2d p = truth[key];
    for (const auto& r : scan.readings)
      out.push_back({std::hypot((p - Eigen::Vector2d(5, -3)).norm(), 2.0), r.rssi_dbm, p});
  }
  return out;
}

// Ordinary least squares of rssi = p0 − 10 η log10(d): returns p0, η, residual std.
Eigen::Vector3d fit(const std::vector<Reading>& rs) {
  Eigen::MatrixXd A(rs.size(), 2);
  Eigen::VectorXd b(rs.size());
  for (size_t i = 0; i < rs.size(); ++i) {
    A(i, 0) = 1;
    A(i, 1) = -10 * std::log10(rs[i].d);
    b(i) = rs[i].rssi;
  }
  const Eigen::Vector2d x = A.colPivHouseholderQr().solve(b);
  const double sigma = std::sqrt((A * x - b).squaredNorm() / (rs.size() - 2));
  return {x(0), x(1), sigma};
}

// One AP 2 m above the receiver (z = 2.5 vs 0.5), 2 m off the path: distances 2.8 .. 31 m.
const char* kOneAp =
    "aps:\n  - {position: [5, -3, 2.5], p0_dbm: -32, eta: 2.2, frequency_mhz: 5180}\n";

TEST(SimRadio, FitRecoversPathLossAndNoiseWithShadowingAndWallsOff) {
  TempWorld world(kOneAp);
  const auto rs = collect(world.str(), "noise_sigma_db: 2, shadowing_sigma_db: 0, wall_loss_db: 0");
  ASSERT_GT(rs.size(), 1500u);
  const Eigen::Vector3d f = fit(rs);
  EXPECT_NEAR(f(0), -32.0, 0.5);
  EXPECT_NEAR(f(1), 2.2, 0.05);
  // Quantisation to whole dBm adds 1/12 dB² of variance.
  EXPECT_NEAR(f(2), std::sqrt(4.0 + 1.0 / 12), 0.15);
}

TEST(SimRadio, ShadowingAddsSpreadThatIsSpatiallyCorrelated) {
  TempWorld world(kOneAp);
  const auto rs = collect(world.str(), "noise_sigma_db: 0, shadowing_sigma_db: 5, "
                                       "correlation_m: 4, wall_loss_db: 0");
  const Eigen::Vector3d f = fit(rs);
  EXPECT_GT(f(2), 2.5);  // one realisation of a σ = 5 dB field over a finite path
  EXPECT_LT(f(2), 8.0);
  // Readings 0.2 m apart (consecutive at 2 m/s, 10 Hz) agree far better than the spread.
  double diff2 = 0;
  for (size_t i = 1; i < rs.size(); ++i) {
    const double model_step = -22.0 * std::log10(rs[i].d / rs[i - 1].d);
    diff2 += std::pow(rs[i].rssi - rs[i - 1].rssi - model_step, 2);
  }
  EXPECT_LT(std::sqrt(diff2 / (rs.size() - 1)), 0.5 * f(2));
}

TEST(SimRadio, EachWallCrossedAttenuates) {
  // A wall along y = 10 splits the loop: readings north of it cross one wall.
  TempWorld walled(std::string(kOneAp) + "walls:\n  - {points: [[-20, 10], [40, 10]]}\n");
  const auto rs = collect(walled.str(), "noise_sigma_db: 0, shadowing_sigma_db: 0, wall_loss_db: 6");
  double south = 0, north = 0;
  int ns = 0, nn = 0;
  for (const auto& r : rs) {
    const double excess = r.rssi - (-32 - 22 * std::log10(r.d));
    if (r.p.y() < 9.5) south += excess, ++ns;
    if (r.p.y() > 10.5) north += excess, ++nn;
  }
  ASSERT_GT(ns, 100);
  ASSERT_GT(nn, 100);
  EXPECT_NEAR(south / ns, 0.0, 0.3);
  EXPECT_NEAR(north / nn, -6.0, 0.3);
}

TEST(SimRadio, ReadingsBelowTheFloorAreNotReported) {
  TempWorld world("aps:\n  - {position: [5, -3, 2.5], p0_dbm: -60, eta: 3.0}\n");
  const auto rs = collect(world.str(), "noise_sigma_db: 0.5, shadowing_sigma_db: 0, floor_dbm: -95");
  ASSERT_FALSE(rs.empty());
  double far = 0;
  for (const auto& r : rs) {
    EXPECT_GE(r.rssi, -95);
    far = std::max(far, r.d);
  }
  EXPECT_LT(far, 19.0);  // -60 - 30 log10(d) < -95 beyond ~15 m: the far side is silent
}

}  // namespace
}  // namespace wisp
