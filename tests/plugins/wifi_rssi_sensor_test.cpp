// wifi_rssi on a synthetic log-distance world: known APs, seeded shadowing, a mapping walk
// at surveyed poses and held-out scans scored against truth. Checks the AP map, tracking,
// degenerate scans, data anomalies and the save / load round trip.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "loader.hpp"
#include "wisp/error.hpp"
#include "wisp/floor_plan.hpp"
#include "wisp/residuals/rssi.hpp"
#include "wisp/sensor.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;

// Records what the sensor emits; has no state of its own.
class StubEstimator : public Estimator {
 public:
  void add(const Measurement& m) override { seen.push_back(m); }
  std::optional<StampedPose> latest_pose() const override { return std::nullopt; }
  std::optional<Pose3> pose_at(double) const override { return pose; }
  Trajectory trajectory() const override { return track; }
  std::vector<Measurement> seen;
  Trajectory track;
  std::optional<Pose3> pose;
};

struct TrueAp {
  std::string bssid;
  Eigen::Vector2d p;
  double p0, eta;
};

// A 40 m x 30 m floor with 12 APs, path loss varying per AP, shadowing sigma 4 dB, and the
// losses of the walls of `walls` if given.
class World {
 public:
  explicit World(uint64_t seed, const FloorPlan* walls = nullptr) : walls_(walls), rng_(seed) {
    std::uniform_real_distribution<double> ux(0, 40), uy(0, 30), up0(-45, -35), ueta(2.0, 3.0);
    for (int i = 0; i < 12; ++i) {
      char id[32];
      std::snprintf(id, sizeof id, "00:11:22:33:44:%02x", i);
      aps.push_back({id, {ux(rng_), uy(rng_)}, up0(rng_), ueta(rng_)});
    }
  }
  WifiScan scan(const Eigen::Vector2d& at) {
    std::normal_distribution<double> noise(0, 4.0);
    WifiScan s;
    for (const auto& ap : aps) {
      const double d = std::sqrt((ap.p - at).squaredNorm() + 1.0);
      double rssi = path_loss_dbm(ap.p0, ap.eta, d, 1.0) + noise(rng_);
      if (walls_) rssi -= walls_->loss_db(ap.p, at);
      if (rssi < -95) continue;  // not heard
      s.readings.push_back({ap.bssid, "net", std::round(rssi), 2437, 0});
    }
    return s;
  }
  std::vector<TrueAp> aps;

 private:
  const FloorPlan* walls_;
  std::mt19937_64 rng_;
};

Sample gt_sample(double t, const std::string& stream, const Eigen::Vector2d& p) {
  Sample s;
  s.t = t;
  s.stream = stream;
  s.payload = GroundTruthSample{Pose3(Eigen::Vector3d(p.x(), p.y(), 0), Eigen::Quaterniond::Identity())};
  return s;
}
Sample wifi_sample(double t, WifiScan scan) {
  Sample s;
  s.t = t;
  s.stream = "wifi";
  s.payload = std::move(scan);
  return s;
}

class WifiRssiTest : public ::testing::Test {
 protected:
  PluginHandle<Sensor> make(const std::string& yaml) {
    const FoundPlugin& p = loader_.find("wifi_rssi", PluginKind::kSensor);
    ConfigNode n = parse_config_string(yaml.empty() ? "{}" : yaml, "test.yaml");
    p.descriptor->schema().validate(n, "sensors[0]");
    auto root = std::make_shared<ConfigNode>(n);
    auto s = loader_.create<Sensor>(p, Config(root, root.get(), "sensors[0]", 1));
    s->start();
    return s;
  }
  // A lawnmower survey every metre (2 m lanes), then `held_out` random points to track.
  void feed(Sensor& s, World& w, int held_out, bool map = true, uint64_t seed = 7) {
    double t = 0;
    if (map)
      for (int lane = 0; lane <= 15; ++lane)
        for (int i = 0; i <= 40; ++i) {
          const Eigen::Vector2d p(lane % 2 ? 40 - i : i, 2.0 * lane);
          t += 1.0;
          step(s, gt_sample(t, "survey_pose", p));
          step(s, wifi_sample(t, w.scan(p)));
        }
    std::mt19937_64 rng(seed);
    std::uniform_real_distribution<double> ux(2, 38), uy(2, 28);
    for (int i = 0; i < held_out; ++i) {
      const Eigen::Vector2d p(ux(rng), uy(rng));
      t += 1.0;
      step(s, gt_sample(t, "groundtruth", p));
      step(s, wifi_sample(t, w.scan(p)));
    }
    SensorOutput out;
    s.finish(est_, out);
  }
  void step(Sensor& s, const Sample& sample) {
    SensorOutput out;
    ASSERT_TRUE(s.accepts(sample));
    s.process(sample, est_, out);
    for (auto& m : out.measurements) est_.add(m);
    health_.insert(health_.end(), out.health.begin(), out.health.end());
  }
  std::vector<PoseFix> fixes() const {
    std::vector<PoseFix> f;
    for (const auto& m : est_.seen)
      if (const auto* p = std::get_if<PoseFix>(&m)) f.push_back(*p);
    return f;
  }

  PluginLoader loader_{{WISP_BUILD_PLUGIN_DIR}};
  StubEstimator est_;
  std::vector<HealthReport> health_;
};

struct Row {
  double x, y, p0, eta;
};
std::map<std::string, Row> read_aps(const std::string& file) {
  std::ifstream in(file);
  std::string line;
  std::getline(in, line);
  EXPECT_EQ(line, "ap_id,x_m,y_m,p0_dbm,eta,sigma_db,observations,cov_xx,cov_xy,cov_yy");
  std::map<std::string, Row> out;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string id, f;
    std::getline(ss, id, ',');
    std::vector<double> v;
    while (std::getline(ss, f, ',')) v.push_back(std::stod(f));
    EXPECT_EQ(v.size(), 9u) << line;
    out[id] = {v[0], v[1], v[2], v[3]};
  }
  return out;
}

// How far a saved map (aps.csv in `dir`) is from the world's APs.
struct MapQuality {
  double ap_rmse = 0, eta_error_max = 0;
};
MapQuality map_quality(const World& w, const fs::path& dir) {
  MapQuality q;
  const auto aps = read_aps((dir / "aps.csv").string());
  for (const auto& ap : w.aps) {
    const Row& r = aps.at(ap.bssid);
    q.ap_rmse += (Eigen::Vector2d(r.x, r.y) - ap.p).squaredNorm() / w.aps.size();
    q.eta_error_max = std::max(q.eta_error_max, std::abs(r.eta - ap.eta));
  }
  q.ap_rmse = std::sqrt(q.ap_rmse);
  return q;
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path temp_dir(const std::string& name) {
  const fs::path d = fs::temp_directory_path() / ("wisp_wifi_" + name + std::to_string(::getpid()));
  fs::remove_all(d);
  return d;
}

TEST_F(WifiRssiTest, MapsEveryApWithinMetresOfTruth) {
  World w(1);
  const fs::path dir = temp_dir("map");
  auto s = make("rssi_threshold_dbm: -90\nsave_map: " + dir.string());
  feed(*s, w, 0);
  const auto aps = read_aps((dir / "aps.csv").string());
  ASSERT_EQ(aps.size(), w.aps.size());
  double sq = 0;
  for (const auto& ap : w.aps) {
    const Row& r = aps.at(ap.bssid);
    const double e = (Eigen::Vector2d(r.x, r.y) - ap.p).norm();
    sq += e * e;
    // Hundreds of readings each, sigma 4 dB: measured 0.08-0.59 m per AP, η within 0.14.
    EXPECT_LT(e, 2.0) << ap.bssid;
    EXPECT_NEAR(r.eta, ap.eta, 0.5) << ap.bssid;
  }
  EXPECT_LT(std::sqrt(sq / w.aps.size()), 1.0);
  fs::remove_all(dir);
}

TEST_F(WifiRssiTest, TracksHeldOutScansAndScoresTheBaselines) {
  World w(2);
  auto s = make("rssi_threshold_dbm: -90");
  feed(*s, w, 100);
  const Metrics m = s->metrics();
  EXPECT_EQ(m.at("tracking_scans"), 100);
  EXPECT_EQ(m.at("fixes"), 100);
  EXPECT_EQ(m.at("tracking_count"), 100);
  // 12 APs, sigma 4 dB, single scans: measured tracking 3.08 m RMSE, WKNN 4.26 m, NN 5.50 m
  // on the 1 m x 2 m survey grid. The model of the APs beats the fingerprints.
  EXPECT_LT(m.at("tracking_rmse_m"), 4.0);
  EXPECT_LT(m.at("tracking_rmse_m"), m.at("baselines.wknn_rmse_m"));
  EXPECT_GT(m.at("baselines.nn_rmse_m"), 0);
  EXPECT_LT(m.at("baselines.wknn_rmse_m"), 6.0);
  const auto f = fixes();
  ASSERT_EQ(f.size(), 100u);
  for (const auto& fix : f) {
    EXPECT_TRUE(fix.pose.t.allFinite());
    EXPECT_TRUE(fix.information.allFinite());
    EXPECT_GT(fix.information(0, 0), 0);
    // Only x and y are constrained.
    EXPECT_EQ((fix.information.block<4, 4>(2, 2).norm()), 0.0);
    EXPECT_EQ((fix.information.block<2, 4>(0, 2).norm()), 0.0);
  }
  ASSERT_EQ(health_.size(), 100u);
  for (const auto& h : health_) EXPECT_GT(h.min_eigenvalue, 0);
}

TEST_F(WifiRssiTest, AFloorPlanModelsTheWallsTheReadingsCrossed) {
  // Offices 10 m x 15 m: partitions of 5 dB, losses the plain model mistakes for distance.
  const fs::path plan = temp_dir("plan").string() + ".yaml";
  std::ofstream(plan) << "walls:\n"
                         "  - {points: [[10, 0], [10, 30]], loss_db: 5}\n"
                         "  - {points: [[20, 0], [20, 30]], loss_db: 5}\n"
                         "  - {points: [[30, 0], [30, 30]], loss_db: 5}\n"
                         "  - {points: [[0, 15], [40, 15]], loss_db: 5}\n";
  const FloorPlan walls = load_floor_plan(plan.string(), 3.0);
  struct Outcome : MapQuality {
    double tracking_rmse;
  };
  auto run = [&](const std::string& model) {
    World w(5, &walls);  // the same readings for both runs
    const fs::path dir = temp_dir("planmap");
    auto s = make("rssi_threshold_dbm: -90\nsave_map: " + dir.string() + "\n" + model);
    feed(*s, w, 100);
    const Outcome o{map_quality(w, dir), s->metrics().at("tracking_rmse_m")};
    fs::remove_all(dir);
    return o;
  };
  const Outcome plain = run("");
  const Outcome multiwall = run("model: {floor_plan: " + plan.string() + "}");
  // Measured: APs 0.40 m RMSE with the walls modelled against 1.00 m without, the worst η
  // off by 0.35 against 1.78 (the plain fit bends η to explain the walls); tracking 3.71 m
  // against 3.95 m (12 APs at 4 dB shadowing leave little to gain per scan).
  EXPECT_LT(multiwall.ap_rmse, 0.6 * plain.ap_rmse);
  EXPECT_LT(multiwall.eta_error_max, 0.5);
  EXPECT_GT(plain.eta_error_max, 0.8);
  EXPECT_LT(multiwall.tracking_rmse, plain.tracking_rmse);
  fs::remove(plan);
}

TEST_F(WifiRssiTest, AWallLossTheFloorPlanDoesNotGiveIsEstimatedFromTheMappingReadings) {
  // The same offices, their partitions without a loss of their own; the readings lose 5 dB
  // at each, the sensor starts from 0 dB.
  const fs::path plan = temp_dir("plan").string() + ".yaml";
  std::ofstream(plan) << "walls:\n"
                         "  - {points: [[10, 0], [10, 30]]}\n"
                         "  - {points: [[20, 0], [20, 30]]}\n"
                         "  - {points: [[30, 0], [30, 30]]}\n"
                         "  - {points: [[0, 15], [40, 15]]}\n";
  const FloorPlan truth = load_floor_plan(plan.string(), 5.0);
  struct Outcome : MapQuality {
    Metrics metrics;
  };
  auto run = [&](bool estimate) {
    World w(5, &truth);
    const fs::path dir = temp_dir("estmap");
    auto s = make("rssi_threshold_dbm: -90\nsave_map: " + dir.string() +
                  "\nmodel: {floor_plan: " + plan.string() + ", wall_loss_db: 0, " +
                  "estimate_wall_loss: " + (estimate ? "true" : "false") + "}");
    feed(*s, w, 100);
    const Outcome o{map_quality(w, dir), s->metrics()};
    fs::remove_all(dir);
    return o;
  };
  const Outcome estimated = run(true), fixed = run(false);
  // Readings under -95 dBm go unheard, so behind several walls only the strongest remain and
  // the estimate falls short of the truth (measured 3.8 dB for 5).
  EXPECT_NEAR(estimated.metrics.at("model.wall_loss_db"), 5.0, 1.5);
  EXPECT_GT(estimated.metrics.at("model.wall_loss_readings"), 100);
  EXPECT_LT(estimated.metrics.at("model.wall_loss_se_db"), 0.5);
  EXPECT_EQ(fixed.metrics.at("model.wall_loss_db"), 0.0);
  EXPECT_EQ(fixed.metrics.count("model.wall_loss_se_db"), 0u);
  // The map solved at the estimate is the better one: η no longer bends to the walls.
  EXPECT_LT(estimated.ap_rmse, fixed.ap_rmse);
  EXPECT_LT(estimated.eta_error_max, fixed.eta_error_max);
  std::cout << "estimated " << estimated.metrics.at("model.wall_loss_db") << " dB: APs "
            << estimated.ap_rmse << " m RMSE, worst eta off by " << estimated.eta_error_max
            << "; at 0 dB " << fixed.ap_rmse << " m, " << fixed.eta_error_max << "\n";
  fs::remove(plan);
}

TEST_F(WifiRssiTest, AMalformedFloorPlanIsAConfigErrorNamingItsLine) {
  const fs::path plan = temp_dir("badplan").string() + ".yaml";
  std::ofstream(plan) << "walls:\n  - {points: [[0, 0], [1, 2, 3]]}\n";
  try {
    make("model: {floor_plan: " + plan.string() + "}");
    ADD_FAILURE() << "a bad floor plan was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(plan.string() + ":2:"), std::string::npos) << e.what();
  }
  fs::remove(plan);
}

TEST_F(WifiRssiTest, ScansWithFewerThanThreeMappedApsGiveNoFixAndNoNaN) {
  World w(3);
  auto s = make("rssi_threshold_dbm: -90");
  feed(*s, w, 0);
  for (int n = 0; n <= 2; ++n) {
    WifiScan scan;
    for (int i = 0; i < n; ++i) scan.readings.push_back({w.aps[i].bssid, "net", -50.0, 2437, 0});
    scan.readings.push_back({"aa:bb:cc:dd:ee:ff", "", -40.0, 2437, 0});  // never mapped
    step(*s, wifi_sample(1000.0 + n, scan));
  }
  EXPECT_TRUE(fixes().empty());
  ASSERT_EQ(health_.size(), 3u);
  for (const auto& h : health_) {
    EXPECT_TRUE(std::isfinite(h.min_eigenvalue));
    EXPECT_EQ(h.min_eigenvalue, 0.0);
  }
  EXPECT_EQ(s->metrics().at("no_fix.too_few_aps"), 3);
}

TEST_F(WifiRssiTest, AnEmptyMapGivesNoFix) {
  World w(4);
  auto s = make("");
  step(*s, wifi_sample(1.0, w.scan({10, 10})));
  EXPECT_TRUE(fixes().empty());
  ASSERT_EQ(health_.size(), 1u);
  EXPECT_EQ(health_[0].min_eigenvalue, 0.0);
}

TEST_F(WifiRssiTest, DataAnomaliesAreCountedWarnings) {
  auto s = make("rssi_threshold_dbm: -90");
  WifiScan scan;
  scan.readings = {{"aa:00:00:00:00:01", "", -50, 2437, 0},
                   {"aa:00:00:00:00:01", "", -45, 2437, 0},   // duplicate: keep -45
                   {"aa:00:00:00:00:02", "", 3, 2437, 0},     // > 0 dBm
                   {"aa:00:00:00:00:03", "", -130, 2437, 0},  // < -120 dBm
                   {"aa:00:00:00:00:04", "", std::nan(""), 2437, 0}};
  step(*s, gt_sample(5.0, "survey_pose", {0, 0}));
  step(*s, wifi_sample(5.0, scan));
  step(*s, wifi_sample(4.0, scan));  // time went backwards: dropped
  const Metrics m = s->metrics();
  EXPECT_EQ(m.at("warnings.duplicate_bssid"), 1);
  EXPECT_EQ(m.at("warnings.rssi_out_of_range"), 3);
  EXPECT_EQ(m.at("warnings.time_backwards"), 1);
  EXPECT_EQ(m.at("mapping_readings"), 1);  // only the -45 dBm reading
  EXPECT_EQ(m.at("mapping_scans"), 1);
}

TEST_F(WifiRssiTest, StrictModeMakesAnomaliesDataErrors) {
  auto s = make("strict: true");
  WifiScan dup;
  dup.readings.push_back({"aa:00:00:00:00:01", "", -50, 2437, 0});
  dup.readings.push_back({"aa:00:00:00:00:01", "", -45, 2437, 0});
  SensorOutput out;
  StubEstimator e;
  try {
    s->process(wifi_sample(1.0, dup), e, out);
    FAIL() << "expected a DataError";
  } catch (const DataError& err) {
    EXPECT_NE(std::string(err.what()).find("aa:00:00:00:00:01"), std::string::npos) << err.what();
  }
  WifiScan ok;
  ok.readings = {{"aa:00:00:00:00:01", "", -50, 2437, 0}};
  s->process(wifi_sample(2.0, ok), e, out);
  EXPECT_THROW(s->process(wifi_sample(1.5, ok), e, out), DataError);
}

TEST_F(WifiRssiTest, SavedMapLoadsBackAndTracksTheSame) {
  World w(5);
  const fs::path a = temp_dir("a"), b = temp_dir("b");
  auto first = make("rssi_threshold_dbm: -90\nsave_map: " + a.string());
  feed(*first, w, 30, true, 11);
  const auto fixes_a = fixes();
  ASSERT_EQ(fixes_a.size(), 30u);
  est_.seen.clear();

  // A second run that only tracks, from the saved map, with the same scans.
  World w2(5);
  feed(*make("rssi_threshold_dbm: -90"), w2, 0);  // replays the survey's draws of the RNG
  est_.seen.clear();
  auto second = make("rssi_threshold_dbm: -90\nload_map: " + a.string() + "\nsave_map: " + b.string());
  feed(*second, w2, 30, false, 11);
  const auto fixes_b = fixes();
  ASSERT_EQ(fixes_b.size(), fixes_a.size());
  for (size_t i = 0; i < fixes_a.size(); ++i)
    EXPECT_LT((fixes_a[i].pose.t - fixes_b[i].pose.t).norm(), 1e-9) << i;
  const Metrics m = second->metrics();
  EXPECT_EQ(m.at("loaded_aps"), w.aps.size());
  EXPECT_EQ(m.at("aps"), w.aps.size());
  EXPECT_GT(m.at("loaded_fingerprints"), 600);
  EXPECT_EQ(m.at("baselines.wknn_count"), 30);
  EXPECT_EQ(slurp(a / "aps.csv"), slurp(b / "aps.csv"));
  EXPECT_EQ(slurp(a / "radiomap.csv"), slurp(b / "radiomap.csv"));
  fs::remove_all(a);
  fs::remove_all(b);
}

TEST_F(WifiRssiTest, MalformedMapFileIsADataErrorWithLine) {
  const fs::path d = temp_dir("bad");
  fs::create_directories(d);
  std::ofstream(d / "aps.csv") << "ap_id,x_m,y_m,p0_dbm,eta,sigma_db,observations,cov_xx,cov_xy,cov_yy\n"
                               << "a,1,2,-40,2,3,4,1,0,1\nb,1,oops,-40,2,3,4,1,0,1\n";
  std::ofstream(d / "radiomap.csv") << "fingerprint,t_s,x_m,y_m,ap_id,rssi_dbm\n";
  try {
    make("load_map: " + d.string());
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("aps.csv:3"), std::string::npos) << e.what();
  }
  fs::remove_all(d);
}

TEST_F(WifiRssiTest, BandKeyingAndDenyLists) {
  const fs::path d = temp_dir("band");
  auto s = make("rssi_threshold_dbm: -90\nmin_observations: 1\nkey_by_band: true\n"
                "deny_ssids: [guest]\nsave_map: " + d.string());
  for (int i = 0; i < 4; ++i) {
    WifiScan scan;
    scan.readings = {{"aa:00:00:00:00:01", "home", -50, 2437, 0},
                     {"aa:00:00:00:00:01", "home", -60, 5180, 0},
                     {"aa:00:00:00:00:09", "guest", -40, 2437, 0}};
    step(*s, gt_sample(i, "survey_pose", {double(i), 0}));
    step(*s, wifi_sample(i, scan));
  }
  SensorOutput out;
  s->finish(est_, out);
  const auto aps = read_aps((d / "aps.csv").string());
  EXPECT_EQ(aps.size(), 2u);
  EXPECT_TRUE(aps.count("aa:00:00:00:00:01@2.4"));
  EXPECT_TRUE(aps.count("aa:00:00:00:00:01@5"));
  EXPECT_EQ(s->metrics().at("warnings.duplicate_bssid"), 0);
  EXPECT_EQ(s->metrics().at("filtered.denied"), 4);
  fs::remove_all(d);
}

TEST_F(WifiRssiTest, FixesInTheEstimatorsFrameAreScoredAfterItsAlignmentToTheTruth) {
  // An estimator's frame starts where the robot starts, not at the truth's origin; its map
  // and fixes live in that frame. The same walk, once in the truth's frame and once in a
  // frame 5 m east and 3 m south of it, turned by 30°.
  auto run = [&](const Eigen::Isometry3d& truth_from_estimator) {
    World w(6);
    est_.track.clear();
    auto s = make("pose_source: estimator\nrssi_threshold_dbm: -90");
    double t = 0;
    for (int lane = 0; lane <= 15; ++lane)
      for (int i = 0; i <= 40; ++i) {
        const Eigen::Vector3d p(lane % 2 ? 40 - i : i, 2.0 * lane, 0);
        est_.pose = Pose3(truth_from_estimator.inverse() * p, Eigen::Quaterniond::Identity());
        est_.track.push_back({t + 1, *est_.pose});
        step(*s, gt_sample(t + 1, "groundtruth", p.head<2>()));
        step(*s, wifi_sample(t += 1, w.scan(p.head<2>())));
      }
    SensorOutput out;
    s->finish(est_, out);
    return s->metrics();
  };
  const Metrics same = run(Eigen::Isometry3d::Identity());
  const Metrics moved = run(Eigen::Isometry3d(Eigen::Translation3d(5, -3, 0) *
                                              Eigen::AngleAxisd(M_PI / 6, Eigen::Vector3d::UnitZ())));
  EXPECT_NEAR(same.at("tracking_frame_offset_m"), 0.0, 1e-6);
  EXPECT_NEAR(moved.at("tracking_frame_offset_m"), std::hypot(5.0, 3.0), 1e-6);
  // Measured 4.56 m and 4.99 m (every scan is tracked before it is mapped, so the first
  // lanes see a young map); unaligned, the moved run's fixes would carry its 5.8 m offset.
  EXPECT_LT(same.at("tracking_rmse_m"), 5.0);
  EXPECT_LT(moved.at("tracking_rmse_m"), 1.2 * same.at("tracking_rmse_m"));
}

TEST_F(WifiRssiTest, EstimatorPosesAndRawRssiOutput) {
  World w(6);
  auto s = make("pose_source: estimator\nrssi_threshold_dbm: -90\nemit_rssi: true");
  double t = 0;
  for (int lane = 0; lane <= 15; ++lane)
    for (int i = 0; i <= 40; ++i) {
      const Eigen::Vector2d p(lane % 2 ? 40 - i : i, 2.0 * lane);
      est_.pose = Pose3(Eigen::Vector3d(p.x(), p.y(), 0), Eigen::Quaterniond::Identity());
      step(*s, wifi_sample(t += 1, w.scan(p)));
    }
  const Metrics m = s->metrics();
  EXPECT_EQ(m.at("mapping_scans"), 656);
  EXPECT_EQ(m.at("aps"), 12);
  size_t rssi = 0;
  for (const auto& x : est_.seen) rssi += std::holds_alternative<Rssi>(x);
  EXPECT_GT(rssi, 1000u);
  EXPECT_GT(m.at("fixes"), 600);
}

}  // namespace
}  // namespace wisp

namespace wisp {
namespace {

// The lawnmower survey as separate walks (one lane each, a gap between lanes), then held-out
// points; returns the sensor's metrics.
class WifiRssiCalibrationTest : public WifiRssiTest {
 protected:
  Metrics survey_in_walks(const std::string& yaml) {
    auto s = make(yaml);
    World w(11);
    double t = 0;
    for (int lane = 0; lane <= 15; ++lane) {
      t += 30.0;  // a new walk
      for (int i = 0; i <= 40; ++i) {
        const Eigen::Vector2d p(lane % 2 ? 40 - i : i, 2.0 * lane);
        t += 1.0;
        step(*s, gt_sample(t, "survey_pose", p));
        step(*s, wifi_sample(t, w.scan(p)));
      }
    }
    std::mt19937_64 rng(5);
    std::uniform_real_distribution<double> ux(2, 38), uy(2, 28);
    for (int i = 0; i < 20; ++i) {
      const Eigen::Vector2d p(ux(rng), uy(rng));
      t += 1.0;
      step(*s, gt_sample(t, "groundtruth", p));
      step(*s, wifi_sample(t, w.scan(p)));
    }
    return s->metrics();
  }
};

TEST_F(WifiRssiCalibrationTest, AnOverconfidentModelIsInflatedAndAnHonestOneIsLeftAlone) {
  // The world's shadowing is 4 dB (plus rounding to whole dB). A model that assumes 1.5 dB is
  // overconfident by about (4 / 1.5)² = 7 in variance; one that assumes 6 dB is not.
  const std::string base = "rssi_threshold_dbm: -95\ntracking: {calibrate: true}\n";
  const Metrics tight = survey_in_walks(base + "model: {sigma_db: 1.5}\n");
  const Metrics loose = survey_in_walks(base + "model: {sigma_db: 6}\n");
  EXPECT_GT(tight.at("tracking.calibration_fixes.model"), 300);
  EXPECT_GT(tight.at("tracking.covariance_inflation.model"), 3.0);
  EXPECT_LT(tight.at("tracking.covariance_inflation.model"), 20.0);
  EXPECT_LT(loose.at("tracking.covariance_inflation.model"), 2.0);
  EXPECT_GE(loose.at("tracking.covariance_inflation.model"), 1.0);  // never shrunk
}

}  // namespace
}  // namespace wisp
