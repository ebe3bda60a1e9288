// The simulator's world: the default corridor world loads with the floor area and APs the
// issue asks for, world files are checked like configs, the robot drives its laps with 50 Hz
// odometry, and the same seed gives the same samples.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>

#include "loader.hpp"
#include "sim_test_support.hpp"
#include "wisp/error.hpp"
#include "wisp/source.hpp"

namespace wisp {
namespace {

using test::make_sim;
using test::kWorlds;

namespace fs = std::filesystem;

const char* kCorridorLoop = "[[5.2, 5.2], [36.8, 5.2], [36.8, 15.8], [5.2, 15.8]]";

TEST(SimWorld, DefaultCorridorHasTheFloorAreaAndApsOfThePaperSite) {
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  auto sim = make_sim(loader, "world: {file: " + kWorlds + "corridor.yaml}\nwifi: {enabled: true}\n"
                      "robot: {laps: 1, max_duration_s: 5}\n");
  std::vector<LandmarkEstimate> aps;
  for (const auto& l : sim->groundtruth_landmarks())
    if (l.id.rfind("02:00:00:", 0) == 0) aps.push_back(l);
  ASSERT_EQ(aps.size(), 300u);
  const std::regex bssid("02:00:00:[0-9a-f]{2}:[0-9a-f]{2}:[0-9a-f]{2}");
  int strong = 0, in_building = 0;
  std::set<std::string> ids;
  for (const auto& ap : aps) {
    EXPECT_TRUE(std::regex_match(ap.id, bssid)) << ap.id;
    ids.insert(ap.id);
    if (ap.p0_dbm > -39) ++strong;
    if (ap.position.x() >= 0 && ap.position.x() <= 42 && ap.position.y() >= 0 &&
        ap.position.y() <= 21)
      ++in_building;
  }
  EXPECT_EQ(ids.size(), 300u);
  EXPECT_EQ(aps[0].id, "02:00:00:00:00:00");
  EXPECT_EQ(aps[299].id, "02:00:00:00:01:2b");
  EXPECT_GE(strong, 8);              // a few strong nearby ones ...
  EXPECT_LT(in_building, 60);        // ... and many weak ones around the building
  // WiFi scans hear many of them, on 2.4 and 5 GHz channels.
  std::set<double> freqs;
  size_t readings = 0, scans = 0;
  while (auto s = sim->next()) {
    if (const auto* w = s->as<WifiScan>()) {
      ++scans;
      readings += w->readings.size();
      for (const auto& r : w->readings) {
        freqs.insert(r.frequency_mhz);
        EXPECT_GE(r.rssi_dbm, -95);
        EXPECT_EQ(r.rssi_dbm, std::round(r.rssi_dbm));
      }
    }
  }
  EXPECT_GE(scans, 3u);
  EXPECT_GT(readings / scans, 40u);
  EXPECT_TRUE(freqs.count(2412) || freqs.count(2437) || freqs.count(2462));
  EXPECT_TRUE(std::any_of(freqs.begin(), freqs.end(), [](double f) { return f >= 5180; }));
}

TEST(SimWorld, CorridorLoopLastsFiveMinutesWithFiftyHertzOdometry) {
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  auto sim = make_sim(loader, "world: {file: " + kWorlds + "corridor.yaml, waypoints: " +
                      kCorridorLoop + "}\nrobot: {speed_mps: 0.6, laps: 2}\nwifi: {enabled: true}\n");
  std::map<std::string, size_t> count;
  double last_t = 0, last_wifi = -1;
  while (auto s = sim->next()) {
    EXPECT_GE(s->t, last_t);
    last_t = s->t;
    ++count[s->stream];
    if (s->stream == "wifi") {
      if (last_wifi >= 0) EXPECT_GE(s->t - last_wifi, 0.99);  // 1 Hz, some scans dropped
      last_wifi = s->t;
    }
  }
  EXPECT_GT(last_t, 290.0);
  EXPECT_LT(last_t, 320.0);
  EXPECT_NEAR(count["odom"] / last_t, 50.0, 0.1);
  EXPECT_GT(count["wifi"], 270u);
  EXPECT_LE(count["wifi"], 320u);
  EXPECT_EQ(count.count("rgbd"), 0u);  // camera off unless asked
}

TEST(SimWorld, OdometryBiasMakesTheOdometryDriftOneWay) {
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  const std::string base = "world: {waypoints: [[0, 0], [50, 0]]}\nrobot: {laps: 1, speed_mps: 1}\n"
                           "odometry: {noise_trans: 0, noise_rot: 0, noise_rot_per_m: 0";
  for (double bias : {0.02, -0.02}) {
    auto sim = make_sim(loader, base + ", scale_bias: " + std::to_string(bias) + "}\n");
    Pose3 last;
    double t_last = 0;
    while (auto s = sim->next())
      if (const auto* o = s->as<OdometrySample>()) {
        if (s->t < 49.9) last = o->pose, t_last = s->t;
      }
    // Driving straight at 1 m/s for t_last s: the odometry reports (1 + bias) of it.
    EXPECT_NEAR(last.t.x(), t_last * (1 + bias), 1e-6) << bias;
  }
}

TEST(SimWorld, SurveyLapsRepeatTheFirstLapsGroundTruthOnSurveyPoseAndNoLater) {
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  const std::string base = "world: {waypoints: [[0, 0], [50, 0]]}\nrobot: {laps: 2, speed_mps: 1}\n"
                           "groundtruth: {rate_hz: 10";
  auto sim = make_sim(loader, base + ", survey_laps: 1}\n");
  const auto streams = sim->streams();
  EXPECT_TRUE(std::any_of(streams.begin(), streams.end(),
                          [](const StreamInfo& i) { return i.name == "survey_pose"; }));
  std::map<double, Pose3> truth, survey;
  while (auto s = sim->next())
    if (const auto* g = s->as<GroundTruthSample>())
      (s->stream == "survey_pose" ? survey : truth)[s->t] = g->pose;
  ASSERT_FALSE(survey.empty());
  // 100 m at 1 m/s a lap, a half turn at 0.5 rad/s (2π s) at the far end and, between laps,
  // one at the start: the first lap ends back at the start at 100 + 2π s, the run at
  // 200 + 3·2π s.
  const double lap_s = 100 + 2 * M_PI;
  EXPECT_NEAR(survey.rbegin()->first, lap_s, 0.1 + 1e-9);
  EXPECT_NEAR(truth.rbegin()->first, 200 + 6 * M_PI, 0.1 + 1e-9);
  EXPECT_NEAR(static_cast<double>(survey.size()), lap_s * 10, 2);
  for (const auto& [t, pose] : survey) {
    ASSERT_TRUE(truth.count(t)) << t;
    EXPECT_EQ(pose.t, truth.at(t).t) << t;
  }

  auto none = make_sim(loader, base + "}\n");
  for (const StreamInfo& i : none->streams()) EXPECT_NE(i.name, "survey_pose");
  try {
    make_sim(loader, base + ", survey_laps: 3}\n");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("groundtruth.survey_laps: expected at most robot.laps (2)"),
              std::string::npos) << e.what();
  }
}

TEST(SimWorld, SameSeedSameSamplesOtherSeedOtherDraws) {
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  const std::string yaml = "world: {file: " + kWorlds + "corridor.yaml}\nwifi: {enabled: true}\n"
                           "robot: {max_duration_s: 20}\n";
  auto digest = [&](uint64_t seed) {
    auto sim = make_sim(loader, yaml, seed);
    std::string text;
    while (auto s = sim->next()) {
      text += std::to_string(s->t) + s->stream;
      if (const auto* w = s->as<WifiScan>())
        for (const auto& r : w->readings) text += r.bssid + std::to_string(r.rssi_dbm);
      if (const auto* o = s->as<OdometrySample>()) text += std::to_string(o->pose.t.x());
    }
    return text;
  };
  const std::string a = digest(1);
  EXPECT_EQ(a, digest(1));
  EXPECT_NE(a, digest(2));
}

TEST(SimWorld, WorldFileTypoIsAConfigErrorWithLocationAndSuggestion) {
  const fs::path dir = fs::temp_directory_path() / ("wisp_sim_world_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  std::ofstream(dir / "bad.yaml") << "walls:\n  - {points: [[0, 0], [1, 0]], textur: wall}\n";
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  try {
    make_sim(loader, "world: {file: " + (dir / "bad.yaml").string() + "}\n");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("bad.yaml:2:"), std::string::npos) << m;
    EXPECT_NE(m.find("did you mean 'texture'"), std::string::npos) << m;
  }
  std::ofstream(dir / "bad2.yaml") << "walls:\n  - {points: [[0, 0], [1, 0]], texture: nosuch}\n";
  EXPECT_THROW(make_sim(loader, "world: {file: " + (dir / "bad2.yaml").string() + "}\n"),
               ConfigError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace wisp
