// vision_orb through the plugin ABI: the solvers on synthetic scenes with a known answer
// (self_test), bad frames (missing images, wrong-size depth, all-zero depth) become lost
// frames and never crash, and a whole run on the first 100 7-Scenes frames stays within an
// ATE bound.
#include <nlohmann/json.hpp>

#include "datasets_support.hpp"
#include "wisp/sensor.hpp"

namespace wisp {
namespace {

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
  i.data = std::make_shared<const std::vector<uint8_t>>(size_t(w) * h, fill);
  return i;
}
Image depth16(int w, int h, uint16_t v) {
  Image i;
  i.width = w, i.height = h, i.format = PixelFormat::kDepth16;
  i.data = std::make_shared<const std::vector<uint8_t>>(std::vector<uint8_t>(size_t(w) * h * 2, 0));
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
  // Measured 0.041 m (0.034 m median), no lost frame, on frames 0-99.
  EXPECT_LT(m["ate_rmse_m"].get<double>(), 0.05);
  EXPECT_EQ(m["matched_poses"].get<int>(), 100);
  const auto& v = m["sensors"]["vision_orb"];
  EXPECT_GE(v["keyframes"].get<double>(), 2);
  EXPECT_GE(v["state.ok"].get<double>(), 95);
}

// The whole 600 frames (about 30 s): measured 0.0636 m, no lost frame.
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

}  // namespace
}  // namespace wisp
