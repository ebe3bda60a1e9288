// Vision–WiFi fusion end to end: the challenge configs run, and on real RGB-D data without
// WiFi the whole fusion stack (degeneracy switch, WiFi-gated loop closure) changes nothing.
#include <gtest/gtest.h>

#include <filesystem>
#include <nlohmann/json.hpp>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

namespace fs = std::filesystem;

TEST(FusionE2E, EveryChallengeConfigRunsInPaperMode) {
  for (const char* name : {"corridor", "dark", "occlusion", "featureless", "lookalike"}) {
    TempDir out;
    const CliResult r = run_wisp(std::string("run config/challenge_") + name +
                                 ".yaml --quiet --set sources.0.robot.max_duration_s=1.5 --output " + out.str());
    ASSERT_EQ(r.exit_code, 0) << name << "\n" << r.output;
    const auto m = nlohmann::json::parse(read_file(out.file("metrics.json")));
    // Vision tracks from the first frame, so the paper's switch keeps WiFi out.
    EXPECT_GT(m.at("sensors").at("vision_orb").at("state.ok").get<double>(), 15) << name;
    EXPECT_TRUE(m.at("other").at("fusion").contains("fixes_suppressed")) << name;
  }
}

TEST(FusionE2E, PlotsMarkTheHardStretchOfTheDrive) {
  // The dark challenge's unlit north stretch (x 10-30 m, ~88-121 s into the lap) shaded and
  // labelled in the eigenvalue plot (and the error plot, when it has data); no camera needed
  // to know where the robot is.
  TempDir out;
  const CliResult r = run_wisp(
      "run config/challenge_dark.yaml --quiet --set sources.0.robot.max_duration_s=130 "
      "--set sources.0.camera.enabled=false --set sensors.0.enabled=false --set fusion.mode=all "
      "--set sensors.1.pose_source=estimator --output " + out.str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const std::string svg = read_file(out.file("eigen.svg"));
  EXPECT_NE(svg.find(">dark</text>"), std::string::npos);
  EXPECT_EQ(svg.find(">featureless</text>"), std::string::npos);
}

TEST(FusionE2E, CompareChallengeFilesNameValidVariants) {
  TempDir out;
  // One very short run per variant: every variant's overrides are valid for its base config.
  const CliResult r = run_wisp(
      "compare config/compare_challenge_dark.yaml --quiet --set seeds=[1] "
      "--set 'set=[sources.0.robot.max_duration_s=1]' --output " + out.str());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto c = nlohmann::json::parse(read_file(out.file("compare.json")));
  std::vector<std::string> names;
  for (const auto& v : c.at("variants")) names.push_back(v.at("name"));
  EXPECT_EQ(names, (std::vector<std::string>{"vision", "vision_depth", "paper", "tight", "ekf"}));
  // "vision" is ORB alone (the paper's vision-only: no depth fallback, no WiFi anywhere, not
  // even the fingerprints gating loops); the fusion variants have both.
  const auto metrics = [&](const std::string& variant) {
    return nlohmann::json::parse(read_file(out.file(variant + "/seed_1/metrics.json"))).at("sensors").at("vision_orb");
  };
  for (const std::string v : {"vision", "vision_depth"}) {
    EXPECT_FALSE(metrics(v).contains("loop.rejected_fingerprint")) << v;
    EXPECT_EQ(metrics(v).contains("icp.frames"), v == "vision_depth") << v;
  }
  EXPECT_TRUE(metrics("paper").contains("loop.rejected_fingerprint"));
  EXPECT_TRUE(metrics("paper").contains("icp.frames"));
}

TEST(FusionE2E, SevenScenesWithoutWifiBehavesExactlyAsVisionOnly) {
  const fs::path data = fs::path(WISP_DATA_DIR) / "rgbd/7scenes";
  if (!fs::exists(data)) GTEST_SKIP() << "no " << data.string() << " (shared data)";
  TempDir plain, fused;
  const std::string frames = " --quiet --set sources.0.last=59";
  ASSERT_EQ(run_wisp("run config/vision_7scenes.yaml" + frames + " --output " + plain.str()).exit_code, 0);
  // The full fusion stack configured, with a WiFi sensor that never gets a scan.
  const std::string cfg = fused.write("fused.yaml",
      "include: " + (fs::path(WISP_SOURCE_DIR) / "config/vision_7scenes.yaml").string() + "\n"
      "sources:\n"
      "  - {type: rgbd_7scenes, path: " + data.string() + ", first: 0, last: 59, rate_hz: 30, depth_scale: 1000}\n"
      "sensors:\n"
      "  - {type: vision_orb, inputs: [rgbd], loop: {enabled: true, wifi_gate: true}}\n"
      "  - {type: wifi_rssi, pose_source: estimator}\n"
      "fusion: {mode: degeneracy, primary: vision_orb, fallback: [wifi_rssi]}\n");
  const CliResult r = run_wisp("run " + cfg + " --quiet --output " + fused.file("run"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  EXPECT_EQ(read_file(plain.file("trajectory.tum")), read_file(fused.file("run/trajectory.tum")));
  const auto m = nlohmann::json::parse(read_file(fused.file("run/metrics.json")));
  EXPECT_EQ(m.at("sensors").at("vision_orb").at("loop.rejected_wifi").get<double>(), 0);
}

}  // namespace
}  // namespace wisp
