// vision_orb through the plugin ABI: the solvers on synthetic scenes with a known answer
// (self_test), bad frames (missing images, wrong-size depth, all-zero depth) become lost
// frames and never crash, a whole run on the first 100 7-Scenes frames stays within an
// ATE bound, and on the simulator the heading survives a corner.
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <map>
#include <sstream>

#include "datasets_support.hpp"
#include "wisp/sensor.hpp"

namespace wisp {
namespace {

// Heading (yaw about z, radians) of each pose of a TUM file, by time stamp.
std::map<double, double> tum_yaw(const std::string& path) {
  std::map<double, double> out;
  std::ifstream in(path);
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    double t, x, y, z, qx, qy, qz, qw;
    if (ss >> t >> x >> y >> z >> qx >> qy >> qz >> qw)
      out[t] = std::atan2(2 * (qw * qz + qx * qy), 1 - 2 * (qy * qy + qz * qz));
  }
  return out;
}

struct NullEstimator : Estimator {
  void add(const Measurement&) override {}
  std::optional<StampedPose> latest_pose() const override { return std::nullopt; }
  std::optional<Pose3> pose_at(double) const override { return std::nullopt; }
  Trajectory trajectory() const override { return {}; }
};

PluginHandle<Sensor> make_sensor(const std::string& yaml) {
  auto& loader = test::shared_loader();
  const FoundPlugin& p = loader.find("vision_orb", PluginKind::kSensor);
  ConfigNode n = parse_config_string(yaml, "t.yaml");
  p.descriptor->schema().validate(n, "sensors[0]");
  auto root = std::make_shared<ConfigNode>(n);
  return loader.create<Sensor>(p, Config(root, root.get(), "sensors[0]", 1));
}

TEST(VisionOrb, MotionOnlyOptimisationAndPnpRecoverAKnownPose) {
  auto s = make_sensor("self_test: pose\n");
  const Metrics m = s->metrics();
  EXPECT_LT(m.at("pose.translation_error_m"), 0.005);
  EXPECT_LT(m.at("pose.rotation_error_rad"), 0.002);
  // 30 % of the matches are wrong: about 70 % inliers.
  EXPECT_GT(m.at("pose.inliers"), 0.6 * m.at("pose.matches"));
  EXPECT_LT(m.at("pose.inliers"), 0.8 * m.at("pose.matches"));
  EXPECT_GT(m.at("pose.min_eigenvalue"), 0);
  EXPECT_GT(m.at("pnp.inliers"), 0.6 * m.at("pose.matches"));
  EXPECT_LT(m.at("pnp.translation_error_m"), 0.005);
  EXPECT_LT(m.at("pnp.rotation_error_rad"), 0.002);
}

TEST(VisionOrb, BundleAdjustmentRecoversAPerturbedToyScene) {
  auto s = make_sensor("self_test: ba\n");
  const Metrics m = s->metrics();
  EXPECT_GT(m.at("ba.before.max_pose_error_m"), 0.02);
  EXPECT_LT(m.at("ba.after.max_pose_error_m"), 0.01);
  EXPECT_GT(m.at("ba.before.point_rmse_m"), 0.03);
  EXPECT_LT(m.at("ba.after.point_rmse_m"), 0.5 * m.at("ba.before.point_rmse_m"));
  EXPECT_LT(m.at("ba.after.point_rmse_m"), 0.02);
}

Image gray(int w, int h, uint8_t fill) {
  Image i;
  i.width = w, i.height = h, i.format = PixelFormat::kGray8;
  i.data = std::make_shared<std::vector<uint8_t>>(size_t(w) * h, fill);
  return i;
}
Image depth16(int w, int h, uint16_t v) {
  Image i;
  i.width = w, i.height = h, i.format = PixelFormat::kDepth16;
  i.data = std::make_shared<std::vector<uint8_t>>(std::vector<uint8_t>(size_t(w) * h * 2, 0));
  auto* p = reinterpret_cast<uint16_t*>(const_cast<uint8_t*>(i.data->data()));
  for (size_t k = 0; k < size_t(w) * h; ++k) p[k] = v;
  return i;
}

TEST(VisionOrb, BadFramesAreLostFramesNeverACrash) {
  auto s = make_sensor("{}\n");
  NullEstimator est;
  const CameraIntrinsics k{585, 585, 320, 240, 640, 480};
  std::vector<RgbdFrame> frames(5);
  frames[0] = {gray(640, 480, 128), Image{}, k};              // no depth image
  frames[1] = {Image{}, depth16(640, 480, 1000), k};          // no colour image
  frames[2] = {gray(640, 480, 128), depth16(320, 240, 1000), k};  // depth of another size
  frames[3] = {gray(640, 480, 128), depth16(640, 480, 0), k};     // all-zero depth
  frames[4] = {gray(640, 480, 128), depth16(640, 480, 1000), {}}; // no intrinsics
  for (size_t i = 0; i < frames.size(); ++i) {
    SensorOutput out;
    ASSERT_NO_THROW(s->process(Sample{double(i), "rgbd", frames[i]}, est, out));
    ASSERT_EQ(out.health.size(), 1u);
    EXPECT_EQ(out.health[0].min_eigenvalue, 0);
  }
  const Metrics m = s->metrics();
  EXPECT_EQ(m.at("frames_bad_input"), 4);
  EXPECT_EQ(m.at("state.no_map"), 5);  // a flat grey frame with no depth never starts a map
}

TEST(VisionOrb, First100FramesOf7ScenesWithinTheAteBound) {
  WISP_REQUIRE_DATA(dir, "rgbd/7scenes");
  test::TempDir out;
  const auto r = test::run_wisp("run config/vision_7scenes.yaml --quiet --set sources.0.last=99 --output " +
                                out.str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = nlohmann::json::parse(test::read_file(out.file("metrics.json")));
  // Measured 0.0074 m (0.041 m before the SO(3) fix), no lost frame, on frames 0-99.
  EXPECT_LT(m["ate_rmse_m"].get<double>(), 0.05);
  EXPECT_EQ(m["matched_poses"].get<int>(), 100);
  const auto& v = m["sensors"]["vision_orb"];
  EXPECT_GE(v["keyframes"].get<double>(), 2);
  EXPECT_GE(v["state.ok"].get<double>(), 95);
}

// The whole 600 frames (about 20 s): measured 0.033 m (0.0636 m before the tracker kept its
// poses on SO(3)), no lost frame.
TEST(VisionOrb, All600FramesOf7ScenesWithinTheAteBoundAndNoLostFrame) {
  WISP_REQUIRE_DATA(dir, "rgbd/7scenes");
  test::TempDir out;
  const auto r = test::run_wisp("run config/vision_7scenes.yaml --quiet --output " + out.str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = nlohmann::json::parse(test::read_file(out.file("metrics.json")));
  EXPECT_LT(m["ate_rmse_m"].get<double>(), 0.08);
  EXPECT_EQ(m["matched_poses"].get<int>(), 600);
  EXPECT_EQ(m["sensors"]["vision_orb"]["state.lost"].get<double>(), 0);
}

// Local BA joined at each keyframe (ba.mode inline: the default, what runs on files use) keeps
// a run byte-identical run to run; on a thread of its own (background, for live runs, where a
// keyframe's pose must not wait for it) the tracker still follows every frame within the bound.
TEST(VisionOrb, JoinedBaIsByteIdenticalRunToRunAndBackgroundBaTracksAsWell) {
  WISP_REQUIRE_DATA(dir, "rgbd/7scenes");
  test::TempDir out;
  auto run = [&](const std::string& name, const std::string& mode) {
    const auto r = test::run_wisp("run config/vision_7scenes.yaml --quiet --set sources.0.last=199 "
                                  "--set sensors.0.ba.mode=" + mode + " --output " + out.file(name));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(test::read_file(out.file(name + "/metrics.json")));
  };
  const auto first = run("inline1", "inline");
  run("inline2", "inline");
  const std::string trajectory = test::read_file(out.file("inline1/trajectory.tum"));
  ASSERT_FALSE(trajectory.empty());
  EXPECT_EQ(test::read_file(out.file("inline2/trajectory.tum")), trajectory);
  const auto background = run("background", "background");
  const auto& v = background["sensors"]["vision_orb"];
  EXPECT_EQ(background["matched_poses"].get<int>(), 200);
  EXPECT_EQ(v["state.lost"].get<double>(), 0) << v.dump();
  // Every keyframe after the first was adjusted (the last one's solve may still be running
  // when the frames end).
  EXPECT_GE(v["ba_runs"].get<double>(), v["keyframes"].get<double>() - 2) << v.dump();
  EXPECT_LT(background["ate_rmse_m"].get<double>(), 0.05) << "inline: " << first["ate_rmse_m"];
}

// The simulator's corridor: the end of the south leg facing the east wall (brick tiles, 1.2 m
// away), the 90-degree turn in place at 0.5 rad/s, then the first 10 s up the east leg. Before
// the tracker kept its poses on SO(3), the rotation's skew grew 2.4x a frame between keyframes,
// the prediction went wrong facing the wall and the heading jumped by degrees (measured on this
// path: -8.2 deg and +6.2 deg of heading error, depending on the build; 0.3 deg after).
// A run of vision_orb alone from the end of the simulator's south leg (x 30 m) round the first
// corner and up the east leg of `world`, for `seconds`; `vision_keys` are extra YAML lines of
// the vision_orb section. Every frame is a graph node.
std::string corner_drive(test::TempDir& out, const std::string& world, double seconds,
                         const std::string& vision_keys = "",
                         const std::string& waypoints =
                             "[[30, 5.2], [36.8, 5.2], [36.8, 15.8], [5.2, 15.8], [5.2, 5.2]]",
                         const std::string& inputs = "[rgbd]") {
  const std::string src = WISP_SOURCE_DIR;
  return out.write("drive.yaml",
      "include: " + src + "/config/sim_corridor.yaml\n"
      "run: {name: vision_corner}\n"
      "sources:\n"
      "  - type: sim\n"
      "    world:\n"
      "      file: " + src + "/config/worlds/" + world + "\n"
      "      waypoints: " + waypoints + "\n"
      "    robot: {speed_mps: 0.6, turn_rate_rps: 0.5, laps: 1, max_duration_s: " +
      std::to_string(seconds) + "}\n"
      "    wifi: {enabled: false}\n"
      "    camera: {enabled: true, rate_hz: 15, width: 640, height: 480}\n"
      "sensors:\n"
      "  - type: vision_orb\n"
      "    inputs: " + inputs + "\n"
      "    camera: {optical_forward: true, body_from_camera: [0, 0, 1.0, 0, 0, 0]}\n" +
      vision_keys +
      "estimator: {type: graph, pose: se2, solve_every: 0,\n"
      "            keyframe: {min_translation_m: 0, min_rotation_rad: 0, max_interval_s: 0}}\n");
}

TEST(VisionOrb, SimCornerKeepsTheHeadingWithin2Degrees) {
  test::TempDir out;
  const std::string cfg = corner_drive(out, "corridor.yaml", 25);
  const auto r = test::run_wisp("run " + cfg + " --quiet --output " + out.file("run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto est = tum_yaw(out.file("run/trajectory.tum")), ref = tum_yaw(out.file("run/groundtruth.tum"));
  ASSERT_GT(est.size(), 350u);
  // Heading error against the truth at the same time, relative to the first pose's.
  double offset = 0, worst = 0, end_error = 0, turned = 0;
  bool first = true;
  for (const auto& [t, yaw] : est) {
    auto it = ref.lower_bound(t - 0.01);
    if (it == ref.end() || std::abs(it->first - t) > 0.01) continue;
    const double e = std::remainder(yaw - it->second, 2 * M_PI);
    if (first) offset = e, first = false;
    end_error = std::remainder(e - offset, 2 * M_PI) * 180 / M_PI;
    worst = std::max(worst, std::abs(end_error));
    turned = it->second;
  }
  EXPECT_NEAR(turned, M_PI / 2, 0.01) << "the path should end up the east leg";
  EXPECT_LT(worst, 2.0) << "largest heading error (deg); at the end " << end_error;
  const auto m = nlohmann::json::parse(test::read_file(out.file("run/metrics.json")));
  EXPECT_EQ(m["sensors"]["vision_orb"]["state.lost"].get<double>(), 0);
  EXPECT_LT(m["ate_rmse_m"].get<double>(), 0.05);  // measured 0.014 m
}

// Blind for 15 s on a straight leg (worlds/corridor_occlusion.yaml: someone fills the view
// from 0.3 m, too near for depth): ORB alone, the constant-velocity guess carries every
// frame. Heading change over the drive, estimated minus true, in degrees.
double blind_stretch_heading_error(int velocity_frames) {
  test::TempDir out;
  const std::string cfg = corner_drive(out, "corridor_occlusion.yaml", 33,
      "    lost: {velocity_frames: " + std::to_string(velocity_frames) + "}\n",
      "[[5.2, 5.2], [36.8, 5.2]]");
  const auto r = test::run_wisp("run " + cfg + " --quiet --output " + out.file("run"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  const auto m = nlohmann::json::parse(test::read_file(out.file("run/metrics.json")));
  EXPECT_GT(m["sensors"]["vision_orb"]["state.lost"].get<double>(), 200);
  const auto est = tum_yaw(out.file("run/trajectory.tum")), ref = tum_yaw(out.file("run/groundtruth.tum"));
  if (est.empty()) return 1e9;
  const auto first = ref.lower_bound(est.begin()->first - 0.01);
  const auto last = ref.lower_bound(est.rbegin()->first - 0.01);
  if (first == ref.end() || last == ref.end()) return 1e9;
  const double start = std::remainder(est.begin()->second - first->second, 2 * M_PI);
  const double end = std::remainder(est.rbegin()->second - last->second, 2 * M_PI);
  return std::abs(std::remainder(end - start, 2 * M_PI)) * 180 / M_PI;
}

TEST(VisionOrb, ABlindStretchKeepsTheHeadingOfTheLastTwoSeconds) {
  const double one = blind_stretch_heading_error(1), mean = blind_stretch_heading_error(30);
  // Measured over the 33 s drive: 15.1 degrees from one frame's motion (0.056 a blind
  // frame), 1.15 from the mean of the last 30 (0.001 a blind frame; the rest is what tracking
  // itself drifts, 2 degrees at most in SimCornerKeepsTheHeadingWithin2Degrees).
  EXPECT_GT(one, 5.0);
  EXPECT_LT(mean, 2.0);
  EXPECT_LT(mean, one / 5);
}

// The featureless east leg (plain walls, floor and ceiling; worlds/corridor_featureless.yaml):
// from the end of the south leg, the turn, the whole leg north, the next turn and 6 s west.
// ORB finds nothing to hold; the depth fallback (icp.enabled) carries the motion on the
// walls' shape, leaving the corridor's axis to the constant-velocity guess.
struct FeaturelessLeg {
  double ate_m = 0, heading_error_deg = 0, lost = 0, icp_frames = 0;
};

FeaturelessLeg run_featureless_leg(bool icp) {
  test::TempDir out;
  const std::string cfg = corner_drive(out, "corridor_featureless.yaml", 45,
      "    covariance: {lost_sigma_m: 0.03, lost_sigma_rad: 0.02}\n"
      "    depth: {bf: 150}\n"
      "    icp: {enabled: " + std::string(icp ? "true" : "false") + "}\n");
  const auto r = test::run_wisp("run " + cfg + " --quiet --output " + out.file("run"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  FeaturelessLeg leg;
  const auto m = nlohmann::json::parse(test::read_file(out.file("run/metrics.json")));
  leg.ate_m = m["ate_rmse_m"].get<double>();
  leg.lost = m["sensors"]["vision_orb"]["state.lost"].get<double>();
  leg.icp_frames = m["sensors"]["vision_orb"].value("icp.frames", 0.0);
  const auto est = tum_yaw(out.file("run/trajectory.tum")), ref = tum_yaw(out.file("run/groundtruth.tum"));
  if (est.empty()) return leg;
  const auto first = ref.lower_bound(est.begin()->first - 0.01);
  const auto last = ref.lower_bound(est.rbegin()->first - 0.01);
  if (first == ref.end() || last == ref.end()) return leg;
  const double start = std::remainder(est.begin()->second - first->second, 2 * M_PI);
  const double end = std::remainder(est.rbegin()->second - last->second, 2 * M_PI);
  leg.heading_error_deg = std::abs(std::remainder(end - start, 2 * M_PI)) * 180 / M_PI;
  return leg;
}

TEST(VisionOrb, DepthFallbackCarriesTheFeaturelessLegThroughBothTurns) {
  const FeaturelessLeg orb = run_featureless_leg(false), icp = run_featureless_leg(true);
  // ORB alone: lost up the leg, the constant-velocity guess misses both turns.
  EXPECT_GT(orb.lost, 200);
  EXPECT_GT(orb.heading_error_deg, 45);
  EXPECT_GT(orb.ate_m, 1.0);
  // With the depth fallback: the same frames lost to ORB, every one carried by ICP.
  EXPECT_GT(icp.lost, 200);
  EXPECT_EQ(icp.icp_frames, icp.lost);
  EXPECT_LT(icp.heading_error_deg, 3.0);
  // The corridor's axis is unobservable to the camera here: the leg's length is the guess's
  // (the turn in place left it at rest), for WiFi or a loop closure to correct (2 laps of
  // challenge_featureless with loops, no WiFi: 0.34 m). Measured 3.19 against 4.12 m.
  EXPECT_LT(icp.ate_m, 0.9 * orb.ate_m);
  std::printf("featureless leg: ORB only ATE %.3f m, heading %.2f deg, %g lost; with ICP ATE %.3f m, "
              "heading %.2f deg\n", orb.ate_m, orb.heading_error_deg, orb.lost, icp.ate_m,
              icp.heading_error_deg);
}

// How consistent the motion vision sends for a lost stretch is with its covariance: the
// sensor scores each stretch against the truth (lost.stretch_nees_*, 3 degrees of freedom:
// about 3 when right; its 1 % and 99 % quantiles are 0.115 and 11.34).
nlohmann::json lost_stretch_metrics(const std::string& world, double seconds, const std::string& waypoints,
                                    const std::string& covariance) {
  test::TempDir out;
  const std::string cfg = corner_drive(out, world, seconds,
      "    covariance: " + covariance + "\n"
      "    depth: {bf: 150}\n"
      "    icp: {enabled: true}\n"
      "    loop: {enabled: true, truth_stream: groundtruth}\n",
      waypoints, "[rgbd, groundtruth]");
  const auto r = test::run_wisp("run " + cfg + " --quiet --output " + out.file("run"));
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(test::read_file(out.file("run/metrics.json")))["sensors"]["vision_orb"];
}

// The dark north stretch (worlds/corridor_dark.yaml, x 30 -> 10 m, 33 s): the depth fallback
// carries the walls, the corridor's axis is the guess's, and the robot keeps its speed.
// Measured: NEES 0.0052 with the hand-set sigma, 2.45 estimated; the stretch 0.099 m off.
TEST(VisionOrb, ADarkStretchsCovarianceIsItsError) {
  const std::string path = "[[36.8, 15.8], [5.2, 15.8]]";
  const auto hand = lost_stretch_metrics("corridor_dark.yaml", 50, path, "{lost_sigma_m: 0.03, lost_sigma_rad: 0.02}");
  const auto est = lost_stretch_metrics("corridor_dark.yaml", 50, path, "{lost_from_tracking: true}");
  ASSERT_TRUE(hand.contains("lost.stretch_nees_min"));
  ASSERT_TRUE(est.contains("lost.stretch_nees_min"));
  std::printf("dark stretch: NEES %.3g with the hand-set sigma, %.3g estimated (3 if right); error %.3f m\n",
              hand["lost.stretch_nees_max"].get<double>(), est["lost.stretch_nees_max"].get<double>(),
              est["lost.stretch_error_max_m"].get<double>());
  // 0.03 m a frame growing as a random walk says metres over 500 frames where the error is
  // centimetres: any other sensor (WiFi) would place the stretch.
  EXPECT_LT(hand["lost.stretch_nees_max"].get<double>(), 0.115);
  EXPECT_GT(est["lost.stretch_nees_min"].get<double>(), 0.115);
  EXPECT_LT(est["lost.stretch_nees_max"].get<double>(), 11.34);
  EXPECT_LT(est["lost.stretch_error_max_m"].get<double>(), 0.3);
}

// The featureless east leg: the robot turns in place while lost and sets off up the leg with
// the guess at rest (the corridor's axis unobservable): the covariance must say so, not the
// spread of a robot that keeps its motion. The mean spread of this short drive's tracked
// (straight) frames has seen no set-off, so it is bounded below by the hand-set dynamics
// (covariance.lost_unconfirmed_floor; figures in plugins/vision_orb/README.md).
TEST(VisionOrb, AFeaturelessLegsCovarianceIsNotOverconfident) {
  const auto est = lost_stretch_metrics("corridor_featureless.yaml", 45,
      "[[30, 5.2], [36.8, 5.2], [36.8, 15.8], [5.2, 15.8], [5.2, 5.2]]",
      "{lost_from_tracking: true, lost_unconfirmed_floor: true, lost_sigma_m: 0.03, lost_sigma_rad: 0.02}");
  ASSERT_TRUE(est.contains("lost.stretch_nees_max"));
  std::printf("featureless leg: NEES %.3g (3 if right), error %.3f m, %g of %g lost frames confirmed\n",
              est["lost.stretch_nees_max"].get<double>(), est["lost.stretch_error_max_m"].get<double>(),
              est.value("lost.motion_kept_frames", 0.0), est["state.lost"].get<double>());
  EXPECT_LT(est["lost.stretch_nees_max"].get<double>(), 11.34);
  EXPECT_GT(est.value("lost.motion_unconfirmed_frames", 0.0), 0);
}

}  // namespace
}  // namespace wisp
