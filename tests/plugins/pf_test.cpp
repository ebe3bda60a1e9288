// The particle filter through the loader: a 1-D corridor toy with a known answer, the seed
// reproducing the output whatever the thread count, particles never crossing a wall, a floor
// plan without walkable area, and every particle dying.
#include <gtest/gtest.h>

#include "wisp/pose_residual.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <random>
#include <sstream>

#include "datasets_support.hpp"
#include "wisp/estimator.hpp"
#include "wisp/walkable_area.hpp"

namespace wisp::test {
namespace {

PluginHandle<Estimator> make_pf(const std::string& yaml, uint64_t seed = 1) {
  return make_plugin<Estimator>("pf", PluginKind::kEstimator, yaml, "estimator", seed);
}

RelativePose step(double t0, double t1, double dx, double sigma = 0.05) {
  RelativePose m;
  m.t_from = t0;
  m.t_to = t1;
  m.delta = Pose3::from_pose2(Pose2(dx, 0, 0));
  m.covariance = Matrix6d::Identity() * sigma * sigma;
  return m;
}

// A robot driving +x along a 100 m corridor 1 m wide at 1 m/s from x = 30, ranging to
// beacons at both ends (sigma 0.3 m) once a second.
void drive_corridor(Estimator& pf, double seconds) {
  for (int k = 0; k < int(seconds); ++k) {
    const double t = k, x = 30.0 + t;
    for (const auto& [id, bx] : {std::pair<const char*, double>{"west", 0.0}, {"east", 100.0}})
      pf.add(Range{t, id, std::abs(x - bx), 0.3});
    pf.update();
    for (int j = 0; j < 10; ++j) pf.add(step(t + 0.1 * j, t + 0.1 * (j + 1), 0.1, 0.01));
  }
}

std::string corridor_yaml(const TempDir& dir, const std::string& extra = "") {
  const std::string map = dir.write("beacons.csv", "id,x,y\nwest,0,0\neast,100,0\n");
  return "particles: 3000\nfloor_plan: {bounds: [0, -0.5, 100, 0.5]}\nmap: {file: " + map +
         "}\nloss: {kind: none}\n" + extra;
}

TEST(PfToy, ACorridorOfOneDimensionLocalisesToTheKnownAnswer) {
  TempDir dir;
  auto pf = make_pf(corridor_yaml(dir));
  drive_corridor(*pf, 20);
  const auto last = pf->latest_pose();
  ASSERT_TRUE(last);
  // The last update is at t = 19: x = 49, facing +x.
  EXPECT_DOUBLE_EQ(last->t, 19.0);
  EXPECT_NEAR(last->pose.t.x(), 49.0, 0.3);
  EXPECT_NEAR(last->pose.t.y(), 0.0, 0.3);
  EXPECT_NEAR(last->pose.to_pose2().theta, 0.0, 0.1);
  const auto m = pf->metrics();
  EXPECT_LE(m.at("radius_final_m"), 1.0);
  EXPECT_LE(m.at("converged_at_s"), 5.0);
  EXPECT_EQ(m.at("reinitialisations"), 0);
  EXPECT_GT(m.at("killed_by_walls"), 0);  // particles heading across the corridor leave it
}

Trajectory run_corridor(const TempDir& dir, int threads, uint64_t seed) {
  auto pf = make_pf(corridor_yaml(dir, "threads: " + std::to_string(threads) + "\n"), seed);
  drive_corridor(*pf, 10);
  return pf->trajectory();
}

TEST(PfReproducible, TheSameSeedGivesTheSameOutputWhateverTheThreadCount) {
  TempDir dir;
  const Trajectory a = run_corridor(dir, 1, 7), b = run_corridor(dir, 1, 7),
                   c = run_corridor(dir, 3, 7), d = run_corridor(dir, 1, 8);
  ASSERT_EQ(a.size(), 10u);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_EQ(a.size(), c.size());
  bool differs = false;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].pose.t, b[i].pose.t) << i;
    EXPECT_EQ(a[i].pose.t, c[i].pose.t) << i;  // bit for bit, on 3 threads too
    differs = differs || a[i].pose.t != d[i].pose.t;
  }
  EXPECT_TRUE(differs) << "another seed should draw other particles";
}

TEST(PfWalls, NoParticleEverCrossesAWall) {
  TempDir dir;
  // A 10 m x 10 m room split by a wall at x = 5 from y = 0 to y = 10.
  const std::string plan = dir.write(
      "plan.yaml", "walls:\n  - {points: [[0, 0], [10, 0], [10, 10], [0, 10]], closed: true}\n"
                   "  - {points: [[5, 0], [5, 10]]}\n");
  std::string times = "[";
  for (int k = 0; k < 60; ++k) times += (k ? ", " : "") + std::to_string(k);
  times += "]";
  // All start left of the wall (2.5 m from it, 6 sigma).
  auto pf = make_pf("particles: 2000\ninit: origin\ninit_x_m: 2.5\ninit_y_m: 5\n"
                    "init_sigma_xy_m: 0.4\nmotion: human\nfloor_plan: {file: " + plan +
                    "}\ncloud_file: " + dir.file("cloud.csv") + "\ncloud_times_s: " + times + "\n");
  // Uninformative fixes, one a second: the walkers wander by the human model for a minute.
  for (int k = 0; k < 60; ++k) {
    PoseFix f;
    f.t = k;
    pf->add(f);
    pf->update();
  }
  pf->finish();
  std::ifstream in(dir.file("cloud.csv"));
  std::string line;
  std::getline(in, line);
  size_t rows = 0, right = 0;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    double t, x;
    char comma;
    ss >> t >> comma >> x;
    ++rows;
    right += x > 5.0;
  }
  EXPECT_EQ(rows, 60u * 2000u);
  EXPECT_EQ(right, 0u);
  EXPECT_GT(pf->metrics().at("killed_by_walls"), 100);  // many tried
  EXPECT_EQ(pf->metrics().at("reinitialisations"), 0);
}

TEST(PfConfig, AFloorPlanWithNoWalkableAreaIsAConfigErrorNamingTheFile) {
  TempDir dir;
  const std::string plan = dir.write("flat.yaml", "walls:\n  - {points: [[0, 0], [10, 0]]}\n");
  try {
    make_pf("floor_plan: {file: " + plan + "}\n");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(plan), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no walkable area"), std::string::npos) << e.what();
  }
}

TEST(PfConfig, TurnProbabilitiesThatLeaveAheadNegativeAreAConfigErrorNamingTheKeys) {
  try {
    make_pf("init: origin\nhuman: {p_left: 0.6, p_right: 0.5, p_back: 0.1}\n");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("human.p_left + human.p_right + human.p_back <= 1"), std::string::npos)
        << what;
    EXPECT_NE(what.find("1.2"), std::string::npos) << what;
  }
  EXPECT_NO_THROW(make_pf("init: origin\nhuman: {p_left: 0.4, p_right: 0.4, p_back: 0.2}\n"));
}

// A 20 m x 10 m floor (longitude/latitude 0..2 x 0..1) whose outline is an L (the north-east
// quarter is off the floor) with a 6 m x 4 m shop in its south-east.
std::string l_shaped_mall(const TempDir& dir, bool shop_covers_all = false) {
  dir.write("floor_info.json", R"({"map_info": {"height": 10, "width": 20}})");
  const std::string shop = shop_covers_all ? "[[0, 0], [2, 0], [2, 1], [0, 1], [0, 0]]"
                                           : "[[1.2, 0.1], [1.8, 0.1], [1.8, 0.5], [1.2, 0.5], [1.2, 0.1]]";
  return dir.write("geojson_map.json",
                   R"({"type": "FeatureCollection", "features": [
    {"geometry": {"type": "Polygon", "coordinates": [[[0, 0], [2, 0], [2, 0.5], [1, 0.5], [1, 1], [0, 1], [0, 0]]]}},
    {"geometry": {"type": "Polygon", "coordinates": [)" + shop + "]}}]}");
}

// The particles of a cloud_file: x, y, θ and weight.
std::vector<std::array<double, 4>> cloud_at(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  std::vector<std::array<double, 4>> out;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    double t, x, y, th, w;
    char c;
    ss >> t >> c >> x >> c >> y >> c >> th >> c >> w;
    out.push_back({x, y, th, w});
  }
  return out;
}

TEST(PfStart, AUniformStartDrawsOnlyWhereAWalkerCanStandAndTakesAHeadingFixsHeading) {
  TempDir dir;
  const std::string plan = l_shaped_mall(dir);
  auto pf = make_pf("particles: 4000\ninit: uniform\nfloor_plan: {file: " + plan +
                    "}\ncloud_file: " + dir.file("cloud.csv") + "\ncloud_times_s: [0]\n");
  // pdr's compass fix at a walk's start: a heading of 1 rad (sigma 0.1), no position.
  PoseFix f;
  f.t = 0;
  f.pose = Pose3::from_pose2(Pose2(0, 0, 1.0));
  f.information.setZero();
  f.information(5, 5) = 100.0;
  pf->add(f);
  pf->update();
  pf->finish();
  const auto cloud = cloud_at(dir.file("cloud.csv"));
  ASSERT_EQ(cloud.size(), 4000u);
  const WalkableArea area = load_walkable_area(plan);
  size_t walkable = 0, headed = 0, east_arm = 0;
  for (const auto& p : cloud) {
    walkable += area.contains({p[0], p[1]});
    headed += std::abs(wrap_angle(p[2] - 1.0)) < 0.5;  // 5 sigma
    east_arm += p[0] > 10;
  }
  EXPECT_EQ(walkable, cloud.size());
  EXPECT_EQ(headed, cloud.size());
  // Walkable: 150 m² of the 200 m² box, less the 24 m² shop (a 0.5 m lattice measures it),
  // of which the east arm (x > 10) holds 50 - 24 = 26 m², about 21 % of the particles.
  EXPECT_NEAR(pf->metrics().at("walkable_area_m2"), 126.0, 1.0);
  EXPECT_NEAR(double(east_arm) / cloud.size(), 26.0 / 126.0, 0.03);
}

TEST(PfConfig, AGeojsonPlanWhoseShopsCoverTheOutlineIsAConfigErrorNamingTheFile) {
  TempDir dir;
  const std::string plan = l_shaped_mall(dir, true);
  try {
    make_pf("init: uniform\nfloor_plan: {file: " + plan + "}\n");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(plan), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("no walkable area"), std::string::npos) << e.what();
  }
}

TEST(PfConfig, AUniformStartWithoutAFloorPlanSaysWhatItNeeds) {
  try {
    make_pf("init: uniform\n");
    FAIL() << "expected a ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("floor_plan.file or floor_plan.bounds"),
              std::string::npos) << e.what();
  }
}

TEST(PfRecovery, EveryParticleDyingIsCountedAndTheFilterStartsAgainWithoutNaN) {
  auto pf = make_pf("particles: 500\ninit: origin\ninit_x_m: 5\ninit_y_m: 5\n"
                    "init_sigma_xy_m: 0.1\nfloor_plan: {bounds: [0, 0, 10, 10]}\n");
  PoseFix f;
  f.t = 0;
  pf->add(f);
  pf->update();
  // 20 m east in one step: out of the 10 m box for every particle.
  pf->add(step(0, 1, 20.0));
  f.t = 1;
  pf->add(f);
  pf->update();
  const auto m = pf->metrics();
  EXPECT_EQ(m.at("reinitialisations"), 1);
  EXPECT_EQ(m.at("killed_by_walls"), 500);
  const auto last = pf->latest_pose();
  ASSERT_TRUE(last);
  EXPECT_TRUE(last->pose.t.allFinite());
  EXPECT_TRUE(std::isfinite(m.at("radius_final_m")));
}


PoseFix position_fix(double t, double x, double y, double sigma) {
  PoseFix f;
  f.t = t;
  f.pose = Pose3::from_pose2(Pose2(x, y, 0));
  f.information(0, 0) = f.information(1, 1) = 1.0 / (sigma * sigma);
  return f;
}

TEST(PfRecovery, NonFiniteMeasurementsAreDroppedAndCountedNeverNaN) {
  TempDir dir;
  auto pf = make_pf(corridor_yaml(dir));
  drive_corridor(*pf, 5);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  pf->add(Range{5, "west", nan, 0.3});
  pf->add(Range{5, "east", 65, 0.0});
  pf->add(Rssi{5, "west", nan, 4});
  PoseFix f = position_fix(5, nan, 0, 1);
  pf->add(f);
  pf->add(step(5, 6, nan));
  pf->update();
  drive_corridor(*pf, 3);
  EXPECT_EQ(pf->metrics().at("measurements_dropped"), 5);
  for (const auto& p : pf->trajectory()) ASSERT_TRUE(p.pose.t.allFinite()) << p.t;
  EXPECT_TRUE(std::isfinite(pf->metrics().at("radius_final_m")));
}

TEST(PfStart, AFirstFixStartsWhereItSaysAndALooseMotionIsABreak) {
  auto pf = make_pf("particles: 1000\ninit: first_fix\ninit_sigma_xy_m: 0.1\n");
  // A heading-only fix says nothing of where: the filter waits for a position.
  PoseFix heading;
  heading.t = 0;
  heading.information(5, 5) = 100;
  pf->add(heading);
  pf->update();
  EXPECT_FALSE(pf->latest_pose());
  pf->add(position_fix(1, 50, 20, 0.5));
  pf->update();
  ASSERT_TRUE(pf->latest_pose());
  EXPECT_NEAR(pf->latest_pose()->pose.t.x(), 50, 0.2);
  // The next walk: a motion that may have gone anywhere, then a fix 100 m away.
  pf->add(step(1, 2, 0.0, 1000.0));
  pf->add(position_fix(3, 150, 20, 0.5));
  pf->update();
  EXPECT_NEAR(pf->latest_pose()->pose.t.x(), 150, 0.2);
  const auto m = pf->metrics();
  EXPECT_EQ(m.at("breaks"), 1);
  EXPECT_EQ(m.at("ignored.before_first_fix"), 1);
}

// A measurement type the filter does not know: y against a target, through PoseResidualModel.
struct YIs {
  double y, sigma;
  template <class T>
  bool operator()(const T* pose, T* r) const {
    r[0] = (pose[1] - T(y)) / T(sigma);
    return true;
  }
};

TEST(PfModel, APluginsMeasurementTypeWeighsTheParticles) {
  auto pf = make_pf("particles: 2000\ninit: first_fix\ninit_sigma_xy_m: 2\n");
  pf->add(position_fix(0, 10, 20, 2.0));
  pf->update();
  ASSERT_TRUE(pf->latest_pose());
  for (int k = 1; k <= 5; ++k) {
    ModelMeasurement m;
    m.times = {static_cast<double>(k) * 0.1};
    m.model = std::make_shared<AutoDiffPoseResidual<YIs, 1>>("y_is", YIs{21.0, 0.1});
    pf->add(m);
    pf->update();
  }
  // The spread in y collapses onto the measured 21 m; x keeps the fix's spread.
  EXPECT_NEAR(pf->latest_pose()->pose.t.y(), 21.0, 0.1);
  EXPECT_NEAR(pf->latest_pose()->pose.t.x(), 10.0, 1.0);
  ModelMeasurement two_poses;
  two_poses.times = {0.6, 0.7};
  two_poses.model = std::make_shared<AutoDiffPoseResidual<YIs, 1>>("y_is", YIs{21.0, 0.1});
  pf->add(two_poses);  // a time a pose of the model does not have: not used
  EXPECT_EQ(pf->metrics().at("ignored.model_measurements"), 1);
}

using NamedAps = std::vector<std::pair<std::string, Eigen::Vector2d>>;

// Three laps of a 20 m square driven with good odometry, turning left at each corner; every
// AP heard each metre at the log-distance model (P(d0) -40 dBm, η 2.2) with 2 dB noise.
// Returns where the robot ends.
Pose2 drive_square_loop(Estimator& pf, const NamedAps& aps) {
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0, 2.0);
  Pose2 truth;
  double t = 0;
  for (int lap = 0; lap < 3; ++lap)
    for (int side = 0; side < 4; ++side)
      for (int k = 0; k < 20; ++k) {
        RelativePose m = step(t, t + 1, 1.0, 0.02);
        if (k == 19) m.delta = Pose3::from_pose2(Pose2(1.0, 0, M_PI / 2));
        m.covariance(5, 5) = 1e-4;
        pf.add(m);
        truth = truth.compose(m.delta.to_pose2());
        t += 1;
        for (const auto& [id, p] : aps) {
          const double d = std::sqrt((p - Eigen::Vector2d(truth.x, truth.y)).squaredNorm() + 1.0);
          pf.add(Rssi{t, id, -40.0 - 22.0 * std::log10(d) + noise(rng), 2.0});
        }
        pf.update();
      }
  return truth;
}

TEST(PfSlam, ParticlesLearnTheApsOfALoopFromTheirOwnPaths) {
  // The square loop from a known start; its four APs are never given.
  auto pf = make_pf("particles: 500\ninit: origin\ninit_sigma_xy_m: 0.01\n"
                    "init_sigma_theta_rad: 0.001\nslam: {enabled: true, p0_prior_dbm: -40, "
                    "p0_prior_sigma_db: 2}\npath_loss: {eta: 2.2}\nloss: {kind: none}\n");
  const NamedAps aps = {{"a", {5, 25}}, {"b", {25, 5}}, {"c", {-5, 10}}, {"d", {12, -6}}};
  const Pose2 truth = drive_square_loop(*pf, aps);
  const auto learned = pf->landmarks();
  ASSERT_EQ(learned.size(), 4u);
  for (const auto& l : learned) {
    const auto it = std::find_if(aps.begin(), aps.end(), [&](const auto& a) { return a.first == l.id; });
    ASSERT_NE(it, aps.end());
    EXPECT_LT((l.position.head<2>() - it->second).norm(), 3.0) << l.id;
  }
  EXPECT_EQ(pf->metrics().at("learned_aps"), 4);
  const auto last = pf->latest_pose();
  ASSERT_TRUE(last);
  EXPECT_LT((last->pose.t.head<2>() - Eigen::Vector2d(truth.x, truth.y)).norm(), 1.0);
}

// The loop of the test above with odometry, its four APs and a start known only to 3 m: the
// cloud never comes within convergence_radius_m (odometry cannot tell where the loop is), so a
// shared start from the filter's mean is never placed; each particle placing its own readings
// maps all four, in its own frame (a translation of the truth), so their shape is right.
TEST(PfSlam, ParticlesPlacingTheirOwnReadingsLearnAMapWhoseShapeIsRightWhileTheStartIsUncertain) {
  const NamedAps aps = {{"a", {5, 25}}, {"b", {25, 5}}, {"c", {-5, 10}}, {"d", {12, -6}}};
  auto run = [&](const std::string& placement) {
    auto pf = make_pf("particles: 500\ninit: origin\ninit_sigma_xy_m: 3\n"
                      "init_sigma_theta_rad: 0.001\nslam: {enabled: true, placement: " +
                      placement + ", p0_prior_dbm: -40, p0_prior_sigma_db: 2}\n"
                      "path_loss: {eta: 2.2}\nloss: {kind: none}\n");
    drive_square_loop(*pf, aps);
    return pf;
  };
  auto shared = run("mean");
  EXPECT_EQ(shared->metrics().at("slam_mapped_aps"), 0);
  EXPECT_GT(shared->metrics().at("slam_readings_unplaced"), 900);

  auto own = run("particle");
  EXPECT_EQ(own->metrics().at("slam_mapped_aps"), 4);
  EXPECT_EQ(own->metrics().at("slam_readings_unplaced"), 0);
  std::map<std::string, Eigen::Vector2d> learned;
  for (const auto& l : own->landmarks()) learned[l.id] = l.position.head<2>();
  ASSERT_EQ(learned.size(), 4u);
  for (size_t i = 0; i < aps.size(); ++i)
    for (size_t j = i + 1; j < aps.size(); ++j) {
      const double truth_m = (aps[i].second - aps[j].second).norm();
      const double learned_m = (learned[aps[i].first] - learned[aps[j].first]).norm();
      EXPECT_NEAR(learned_m, truth_m, 2.5) << aps[i].first << "-" << aps[j].first;
    }
}

// Driven straight past an AP 6 m off the line, from a known start: from one line the AP and
// its mirror image fit alike. Each particle trilaterates its own start anyway and takes one of
// the two sides; where along the line and how far off it is are right either way.
TEST(PfSlam, AnApHeardFromOneLineOnlyIsPlacedAtTheRightDistanceOnOneSide) {
  auto pf = make_pf("particles: 400\ninit: origin\ninit_sigma_xy_m: 0.01\n"
                    "init_sigma_theta_rad: 0.001\nslam: {enabled: true, placement: particle, "
                    "p0_prior_dbm: -40, p0_prior_sigma_db: 2}\npath_loss: {eta: 2.2}\n"
                    "loss: {kind: none}\n");
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0, 2.0);
  const Eigen::Vector2d ap(20, 6);
  for (int k = 0; k < 40; ++k) {
    const double t = k + 1;
    RelativePose m = step(k, t, 1.0, 0.02);
    m.covariance(5, 5) = 1e-6;
    pf->add(m);
    const double d = std::sqrt((ap - Eigen::Vector2d(t, 0)).squaredNorm() + 1.0);
    pf->add(Rssi{t, "ap", -40.0 - 22.0 * std::log10(d) + noise(rng), 2.0});
    pf->update();
  }
  const auto learned = pf->landmarks();
  ASSERT_EQ(learned.size(), 1u);
  EXPECT_NEAR(learned[0].position.x(), ap.x(), 2.0);
  EXPECT_NEAR(std::abs(learned[0].position.y()), ap.y(), 2.5);
}

// A walker standing at (5, 5) in a 20 m x 10 m room of five known APs (P(d0) -40 dBm, η 2),
// scanned ten times with 2 dB noise by a phone that reads every AP 12 dB hotter than the map
// says. The mirror image across x = 10, (15, 5), hears the APs in the opposite order.
struct Standing {
  Eigen::Vector2d mean;  ///< the filter's last
  double west_weight;    ///< of its cloud's weight, the share on the truth's side (x < 10)
};
Standing stand_in_a_room_of_five_aps(const std::string& likelihood) {
  TempDir dir;
  const NamedAps aps = {{"a", {2, 2}}, {"b", {10, 8}}, {"c", {18, 3}}, {"d", {6, 9.5}},
                        {"e", {14, 0.5}}};
  std::string csv = "id,x,y,z,p0_dbm,eta\n";
  for (const auto& [id, p] : aps)
    csv += id + "," + std::to_string(p.x()) + "," + std::to_string(p.y()) + ",0,-40,2\n";
  auto pf = make_pf("particles: 4000\ninit: uniform\nmotion: human\nhuman: {speed_mps: 0, "
                    "speed_sigma_mps: 0}\nfloor_plan: {bounds: [0, 0, 20, 10]}\nmap: {file: " +
                    dir.write("aps.csv", csv) + "}\nradio: {likelihood: " + likelihood +
                    "}\ncloud_file: " + dir.file("cloud.csv") + "\ncloud_times_s: [9]\n");
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0, 2.0);
  const Eigen::Vector2d truth(5, 5);
  for (int k = 0; k < 10; ++k) {
    for (const auto& [id, p] : aps) {
      const double d = std::sqrt((p - truth).squaredNorm() + 1.0);
      pf->add(Rssi{double(k), id, -28.0 - 20.0 * std::log10(d) + noise(rng), 2.0});
    }
    pf->update();
  }
  pf->finish();
  double west = 0, total = 0;
  for (const auto& p : cloud_at(dir.file("cloud.csv"))) {
    total += p[3];
    west += p[0] < 10 ? p[3] : 0.0;
  }
  return {pf->latest_pose()->pose.t.head<2>(), west / total};
}

TEST(PfRank, ARankedRadioMapPrefersTheTruePositionToItsMirrorImageWhateverThePhonesGain) {
  const Eigen::Vector2d truth(5, 5);
  const Standing ranked = stand_in_a_room_of_five_aps("rank");
  EXPECT_GT(ranked.west_weight, 0.99);
  // The order of five APs places the walker in a cell of the room, not at a point.
  EXPECT_LT((ranked.mean - truth).norm(), 3.5) << ranked.mean.transpose();
  // The levels, 12 dB off the map, fit no position, and pull the mean further off.
  const Standing levels = stand_in_a_room_of_five_aps("rss");
  RecordProperty("rank_error_m", std::to_string((ranked.mean - truth).norm()));
  RecordProperty("rss_error_m", std::to_string((levels.mean - truth).norm()));
  RecordProperty("rank_west_weight", std::to_string(ranked.west_weight));
  EXPECT_LT((ranked.mean - truth).norm(), (levels.mean - truth).norm())
      << ranked.mean.transpose() << " / " << levels.mean.transpose();
}

// A walker going +x at 1 m/s from the origin towards an AP at (10, 0) (P(d0) -40 dBm, η 2),
// scanned each second without noise (σ 0.5 dB), the particles starting at the origin with any
// heading. One AP has no order, so the rank likelihood weighs nothing: only the motion moves
// the cloud. Returns the share of particles heading towards the AP from where they are.
double share_heading_to_an_approached_ap(bool gradient) {
  TempDir dir;
  auto pf = make_pf("particles: 2000\ninit: origin\ninit_sigma_xy_m: 0.01\n"
                    "init_sigma_theta_rad: 10\nmotion: human\nhuman: {speed_sigma_mps: 0, "
                    "rss_gradient: " + std::string(gradient ? "true" : "false") + "}\n"
                    "floor_plan: {bounds: [-50, -50, 50, 50]}\nmap: {file: " +
                    dir.write("aps.csv", "id,x,y,z,p0_dbm,eta\nap,10,0,0,-40,2\n") +
                    "}\nradio: {likelihood: rank}\ncloud_file: " + dir.file("cloud.csv") +
                    "\ncloud_times_s: [6]\n");
  const Eigen::Vector2d ap(10, 0);
  for (int k = 0; k <= 6; ++k) {
    const double d = std::sqrt((ap - Eigen::Vector2d(k, 0)).squaredNorm() + 1.0);
    pf->add(Rssi{double(k), "ap", -40.0 - 20.0 * std::log10(d), 0.5});
    pf->update();
  }
  pf->finish();
  if (gradient) {
    EXPECT_EQ(pf->metrics().at("rss_trend_cues"), 6);  // every second a rise
  }
  const auto cloud = cloud_at(dir.file("cloud.csv"));
  EXPECT_EQ(cloud.size(), 2000u);
  size_t towards = 0;
  for (const auto& p : cloud)
    towards += std::cos(p[2] - std::atan2(ap.y() - p[1], ap.x() - p[0])) > 0;
  return double(towards) / double(cloud.size());
}

TEST(PfGradient, ARisingReadingTurnsTheCloudsHeadingTowardTheApApproached) {
  const double off = share_heading_to_an_approached_ap(false);
  const double on = share_heading_to_an_approached_ap(true);
  RecordProperty("share_towards_off", std::to_string(off));
  RecordProperty("share_towards_on", std::to_string(on));
  EXPECT_LT(off, 0.5);  // the human model alone: no more than half, as at the start
  EXPECT_GT(on, 0.75);
  EXPECT_GT(on, off + 0.3);
}

// The square loop from a known start, every AP learned per particle but none ever mapped (no
// particle has the 10,000 readings a start needs): the trends of the scans then bias no turn,
// and a filter with human.rss_gradient walks the very particles of one without, bit for bit.
TEST(PfGradient, WithNoApMappedTheGradientOptionChangesNothing) {
  const NamedAps aps = {{"a", {5, 25}}, {"b", {25, 5}}, {"c", {-5, 10}}, {"d", {12, -6}}};
  auto run = [&](const std::string& gradient) {
    auto pf = make_pf("particles: 300\ninit: origin\ninit_sigma_xy_m: 0.5\nmotion: human\n"
                      "human: {rss_gradient: " + gradient + "}\nslam: {enabled: true, "
                      "placement: particle, min_readings: 10000}\npath_loss: {eta: 2.2}\n");
    drive_square_loop(*pf, aps);
    EXPECT_EQ(pf->metrics().at("slam_mapped_aps"), 0);
    return pf->trajectory();
  };
  const Trajectory off = run("false"), on = run("true");
  ASSERT_EQ(off.size(), on.size());
  for (size_t i = 0; i < off.size(); ++i) EXPECT_EQ(off[i].pose.t, on[i].pose.t) << i;
}

}  // namespace
}  // namespace wisp::test
