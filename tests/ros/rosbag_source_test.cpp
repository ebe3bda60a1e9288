// The rosbag source: a bag this test writes (raw colour, depth as compressedDepth RVL and PNG,
// PoseStamped, WiFi JSON) plays back as RgbdFrames whose depth decodes bit-exact with the codec
// plugins, poses and scans at their stamps; a truncated bag is a DataError (exit 3) naming it.
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/String.h>

#include <cstring>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "loader.hpp"
#include "wisp/codec.hpp"
#include "wisp/error.hpp"
#include "wisp/source.hpp"
#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

constexpr int kW = 64, kH = 48, kFrames = 6;


template <typename T>
PluginHandle<T> make(PluginLoader& loader, const std::string& name, PluginKind kind,
                     const std::string& yaml) {
  auto root = std::make_shared<ConfigNode>(parse_config_string(yaml, "test"));
  const FoundPlugin& p = loader.find(name, kind);
  p.descriptor->schema().validate(*root, name);
  return loader.create<T>(p, Config(root, root.get(), name, 0));
}

std::vector<uint16_t> depth_pixels(int i) {
  std::vector<uint16_t> d(kW * kH);
  for (int y = 0; y < kH; ++y)
    for (int x = 0; x < kW; ++x)
      d[y * kW + x] = (x + y) % 7 == 0 ? 0 : static_cast<uint16_t>(500 + 13 * x + 7 * y + 101 * i);
  return d;
}

Image depth_image(const std::vector<uint16_t>& d) {
  Image img;
  img.width = kW, img.height = kH, img.format = PixelFormat::kDepth16;
  const auto* b = reinterpret_cast<const uint8_t*>(d.data());
  img.data = std::make_shared<std::vector<uint8_t>>(b, b + 2 * d.size());
  return img;
}

ros::Time at(double t) { return ros::Time(t); }

// Writes the test bag; depth of even frames is RVL, of odd frames PNG (both ROS framings).
void write_bag(const std::string& file, PluginLoader& loader) {
  auto rvl = make<Codec>(loader, "codec_rvl", PluginKind::kCodec, "framing: ros");
  auto png = make<Codec>(loader, "codec_png", PluginKind::kCodec, "format: png\nlevel: 1");
  rosbag::Bag bag(file, rosbag::bagmode::Write);
  for (int i = 0; i < kFrames; ++i) {
    const double t = 100.0 + 0.1 * i;
    sensor_msgs::Image c;
    c.header.stamp = at(t);
    c.width = kW, c.height = kH, c.encoding = "rgb8", c.step = 3 * kW;
    c.data.resize(3 * kW * kH);
    for (size_t k = 0; k < c.data.size(); ++k) c.data[k] = static_cast<uint8_t>(k * 3 + i);
    bag.write("/cam/color", at(t + 0.001), c);
    sensor_msgs::CompressedImage z;
    z.header.stamp = at(t + 0.004);  // within max_dt of the colour image
    const Image enc = (i % 2 ? png : rvl)->encode(depth_image(depth_pixels(i)));
    if (i % 2) {
      z.format = "16UC1; compressedDepth png";
      z.data.assign(12, 0);
      z.data.insert(z.data.end(), enc.data->begin(), enc.data->end());
    } else {
      z.format = "16UC1; compressedDepth rvl";
      z.data = *enc.data;
    }
    bag.write("/cam/depth", at(t + 0.002), z);
    geometry_msgs::PoseStamped p;
    p.header.stamp = at(t);
    p.pose.position.x = i;
    p.pose.orientation.w = 1;
    bag.write("gt", at(t + 0.003), p);
  }
  std_msgs::String w;
  w.data = R"({"t": 100.25, "readings": [{"bssid": "aa:bb", "rssi_dbm": -61.5}, )"
           R"({"bssid": "cc:dd", "ssid": "lab", "rssi_dbm": -70, "frequency_mhz": 2412}]})";
  bag.write("/wifi", at(100.3), w);
  bag.close();
}

const char* kConfig =
    "rgbd: {color_topic: /cam/color, depth_topic: /cam/depth}\n"
    "poses: {groundtruth: /gt}\n"
    "wifi: {topic: wifi}\n";

TEST(RosbagSource, PlaysFramesPosesAndScansWithDepthBitExact) {
  TempDir dir;
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  write_bag(dir.file("robot.bag"), loader);
  auto source = make<Source>(loader, "rosbag", PluginKind::kSource,
                             "path: " + dir.file("robot.bag") + "\n" + kConfig);
  auto rvl = make<Codec>(loader, "codec_rvl", PluginKind::kCodec, "framing: ros");
  auto png = make<Codec>(loader, "codec_png", PluginKind::kCodec, "format: png");
  ASSERT_EQ(source->streams().size(), 3u);
  EXPECT_EQ(source->size_hint(), std::optional<size_t>(2 * kFrames + 1));
  source->start();
  int frames = 0, poses = 0, scans = 0;
  double last_t = -1;
  while (auto s = source->next()) {
    EXPECT_GE(s->t, last_t);
    last_t = s->t;
    if (const auto* f = s->as<RgbdFrame>()) {
      ASSERT_EQ(s->stream, "rgbd");
      EXPECT_NEAR(s->t, 100.0 + 0.1 * frames, 1e-6);
      EXPECT_EQ(f->color.format, PixelFormat::kRgb8);
      EXPECT_EQ(f->color.data->at(5), static_cast<uint8_t>(15 + frames));
      ASSERT_EQ(f->depth.encoding, frames % 2 ? "png" : "rvl");
      const Image d = (frames % 2 ? png : rvl)->decode(f->depth);
      const auto want = depth_pixels(frames);
      ASSERT_EQ(d.data->size(), 2 * want.size());
      EXPECT_EQ(std::memcmp(d.data->data(), want.data(), d.data->size()), 0) << "frame " << frames;
      EXPECT_EQ(f->intrinsics.width, kW);
      ++frames;
    } else if (const auto* g = s->as<GroundTruthSample>()) {
      EXPECT_EQ(s->stream, "groundtruth");
      EXPECT_DOUBLE_EQ(g->pose.t.x(), poses);
      ++poses;
    } else if (const auto* w = s->as<WifiScan>()) {
      EXPECT_DOUBLE_EQ(s->t, 100.25);  // the JSON's t, not the record time
      ASSERT_EQ(w->readings.size(), 2u);
      EXPECT_EQ(w->readings[1].ssid, "lab");
      EXPECT_DOUBLE_EQ(w->readings[0].rssi_dbm, -61.5);
      ++scans;
    }
  }
  source->stop();
  EXPECT_EQ(frames, kFrames);
  EXPECT_EQ(poses, kFrames);
  EXPECT_EQ(scans, 1);
  EXPECT_EQ(source->metrics().at("unpaired_images"), 0);
}

TEST(RosbagSource, AMissingTopicNamesTheTopicsThatAreThere) {
  TempDir dir;
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  write_bag(dir.file("robot.bag"), loader);
  try {
    make<Source>(loader, "rosbag", PluginKind::kSource,
                 "path: " + dir.file("robot.bag") + "\nposes: {groundtruth: /nope}\n");
    FAIL() << "expected a DataError";
  } catch (const DataError& e) {
    EXPECT_NE(std::string(e.what()).find("no topic '/nope'; the bag has: /cam/color"),
              std::string::npos) << e.what();
  }
}

TEST(RosbagSource, ATruncatedBagFailsTheRunWithExitCode3NamingTheFile) {
  TempDir dir;
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  write_bag(dir.file("robot.bag"), loader);
  const std::string whole = read_file(dir.file("robot.bag"));
  for (const size_t keep : {whole.size() / 2, size_t{13}, whole.size() - 40}) {
    dir.write("cut.bag", whole.substr(0, keep));
    const std::string cfg = dir.write(
        "run.yaml", "sources:\n  - type: rosbag\n    path: cut.bag\n    rgbd: {color_topic: "
                    "/cam/color, depth_topic: /cam/depth}\n    poses: {groundtruth: /gt}\n"
                    "codecs: [{type: codec_rvl}, {type: codec_png}]\n"
                    "estimator: {type: graph}\n");
    const CliResult r = run_wisp("run " + cfg + " --quiet --output " + dir.file("out"));
    EXPECT_EQ(r.exit_code, 3) << "kept " << keep << " bytes: " << r.output;
    EXPECT_NE(r.output.find(dir.file("cut.bag")), std::string::npos) << r.output;
  }
}

TEST(RosbagSource, PlaysWhatWispStreamOfflineRecords) {
  TempDir dir;
  const std::string robot = dir.write(
      "robot.yaml",
      "sources:\n  - type: sim\n    robot: {max_duration_s: 1.99}\n    range: {enabled: false}\n"
      "    camera: {enabled: true, rate_hz: 15, width: 160, height: 120}\n"
      "    wifi: {enabled: true, rate_hz: 2}\n"
      "estimator: {type: graph}\n");
  const CliResult s = run_wisp("stream " + robot + " --offline --bag " + dir.file("sim.bag"));
  ASSERT_EQ(s.exit_code, 0) << s.output;
  EXPECT_NE(s.output.find("streamed 30 frames"), std::string::npos) << s.output;
  const std::string play = dir.write(
      "play.yaml",
      "sources:\n  - type: rosbag\n    path: sim.bag\n"
      "    rgbd: {color_topic: /wisp/color, depth_topic: /wisp/depth, color_format: rgb}\n"
      "    poses: {groundtruth: /wisp/groundtruth}\n    wifi: {topic: /wisp/wifi}\n"
      "codecs: [{type: codec_rvl}, {type: codec_png, name: jpeg, format: jpeg}]\n"
      "estimator: {type: graph}\n");
  const CliResult r = run_wisp("run " + play + " --quiet --output " + dir.file("out"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const auto m = nlohmann::json::parse(read_file(dir.file("out/metrics.json")));
  const auto bag = m["sources"]["rosbag"];
  EXPECT_EQ(bag["frames"].get<double>(), 30) << bag.dump();
  EXPECT_EQ(bag["unpaired_images"].get<double>(), 0) << bag.dump();
  EXPECT_GE(bag["wifi_scans"].get<double>(), 3) << bag.dump();
  EXPECT_GE(bag["poses"].get<double>(), 30) << bag.dump();
}

// speed: 1 hands each sample out when it is due (the latency bench replays a stream so); the
// estimate must not depend on it.
TEST(RosbagSource, AtRealRateTakesAsLongAsTheBagAndEstimatesTheSame) {
  TempDir dir;
  const std::string robot = dir.write(
      "robot.yaml",
      "sources:\n  - type: sim\n    robot: {max_duration_s: 1.99}\n    range: {enabled: false}\n"
      "    camera: {enabled: true, rate_hz: 15, width: 320, height: 240}\n"
      "estimator: {type: graph}\n");
  const CliResult s = run_wisp("stream " + robot + " --offline --bag " + dir.file("sim.bag"));
  ASSERT_EQ(s.exit_code, 0) << s.output;
  auto play = [&](const std::string& speed) {
    const std::string config = dir.write(
        "play" + speed + ".yaml",
        "sources:\n  - type: rosbag\n    path: sim.bag\n    speed: " + speed + "\n"
        "    rgbd: {color_topic: /wisp/color, depth_topic: /wisp/depth, color_format: rgb}\n"
        "codecs: [{type: codec_rvl}, {type: codec_png, name: jpeg, format: jpeg}]\n"
        "sensors: [{type: vision_orb, inputs: [rgbd]}]\n"
        "estimator: {type: graph, pose: se3}\noutputs: {plots: false}\n");
    const CliResult r = run_wisp("run " + config + " --quiet --output " + dir.file("out" + speed));
    EXPECT_EQ(r.exit_code, 0) << r.output;
    return nlohmann::json::parse(read_file(dir.file("out" + speed + "/metrics.json")));
  };
  const auto fast = play("0"), real = play("1");
  EXPECT_EQ(real["sources"]["rosbag"]["frames"].get<double>(), 30);
  // 30 frames at 15 Hz span 29/15 s: at real rate the run cannot end sooner.
  EXPECT_GE(real["runtime_s"].get<double>(), 29.0 / 15) << real.dump();
  std::cout << "runtime " << fast["runtime_s"] << " s as fast as it goes, " << real["runtime_s"]
            << " s at real rate\n";
  const std::string trajectory = read_file(dir.file("out0/trajectory.tum"));
  EXPECT_FALSE(trajectory.empty());
  EXPECT_EQ(read_file(dir.file("out1/trajectory.tum")), trajectory);
  for (const char* key : {"keyframes", "map_points", "state.ok", "state.lost"})
    EXPECT_EQ(fast["sensors"]["vision_orb"][key], real["sensors"]["vision_orb"][key]) << key;
}

TEST(WispStream, OfflineNeedsABagAndBadFlagsAreUsageErrors) {
  EXPECT_EQ(run_wisp("stream config/sim_corridor.yaml --offline").exit_code, 2);
  EXPECT_EQ(run_wisp("stream config/sim_corridor.yaml --depth lz4").exit_code, 2);
  EXPECT_EQ(run_wisp("stream").exit_code, 2);
}

}  // namespace
}  // namespace wisp::test
