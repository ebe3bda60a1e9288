// Remote RGB-D SLAM end to end over ROS on loopback: a private rosmaster, `wisp stream` (the
// robot: 300 simulator frames, colour JPEG, depth RVL) and `wisp run` with the ros_bridge
// source (the server). Every frame must arrive, the depth bit-exact, and the server's ATE
// must equal the local run's on the same encoded frames (the streamer's own recording, played
// with the rosbag source) within 1 cm. Faults: a server that starts after the robot, a corrupt
// compressed frame (lost, counted; the run goes on).
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/String.h>

#include <cmath>
#include <cstring>
#include <functional>
#include <atomic>
#include <mutex>
#include <nlohmann/json.hpp>

#include "loader.hpp"
#include "live_configs.hpp"
#include "ros_support.hpp"
#include "runtime.hpp"
#include "wisp/codec.hpp"
#include "wisp/source.hpp"

namespace wisp::test {
namespace {

constexpr int kFrames = 300;

// The simulator's raw depth frames, made again here from the same config section and seed.
std::vector<std::vector<uint8_t>> simulated_depth(const std::string& config_file, size_t n) {
  auto root = load_run_config(config_file, {});
  ConfigNode& section = root->find("sources")->items[0];
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  const FoundPlugin& p = loader.find("sim", PluginKind::kSource);
  p.descriptor->schema().validate(section, "sim", {"type", "name", "inputs"});
  auto sim = loader.create<Source>(p, Config(root, &section, "sources[0]", derive_seed(1, "sim")));
  std::vector<std::vector<uint8_t>> out;
  sim->start();
  while (out.size() < n) {
    auto s = sim->next();
    if (!s) break;
    if (const auto* f = s->as<RgbdFrame>()) out.push_back(*f->depth.data);
  }
  sim->stop();
  return out;
}

// This process's node (one a process), listening to the streamer's depth topic.
struct Listener {
  std::mutex mu;
  std::vector<sensor_msgs::CompressedImage> depth;
  std::unique_ptr<ros::NodeHandle> nh;
  ros::Subscriber sub, color_sub;  // colour too: the streamer waits for 2 on each topic
  std::atomic<size_t> colors{0};
  std::unique_ptr<ros::AsyncSpinner> spinner;

  void start() {
    if (!ros::isInitialized()) {
      ros::M_string remap;
      ros::init(remap, "wisp_test_listener", ros::init_options::NoSigintHandler);
    }
    nh = std::make_unique<ros::NodeHandle>();
    sub = nh->subscribe<sensor_msgs::CompressedImage>(
        "/wisp/depth", 1000, [this](const sensor_msgs::CompressedImageConstPtr& m) {
          std::lock_guard<std::mutex> lock(mu);
          depth.push_back(*m);
        });
    color_sub = nh->subscribe<sensor_msgs::CompressedImage>(
        "/wisp/color", 1000, [this](const sensor_msgs::CompressedImageConstPtr&) { ++colors; });
    spinner = std::make_unique<ros::AsyncSpinner>(1);
    spinner->start();
  }
  ~Listener() {
    if (spinner) spinner->stop();
    sub.shutdown();
    color_sub.shutdown();
  }
};

TEST(RemoteSlam, SimFramesOverLoopbackArriveWholeBitExactWithTheLocalAte) {
  TempDir dir;
  RosMaster& master = process_master();
  if (!master.ok()) GTEST_SKIP() << master.why();
  const std::string robot = dir.write("robot.yaml", robot_config());
  const std::string server = dir.write("server.yaml", server_config(true));

  Listener listener;
  listener.start();
  const pid_t server_pid = spawn(shell_quote(WISP_EXE) + " run " + shell_quote(server) +
                                 " --quiet --output " + shell_quote(dir.file("out_server")) +
                                 " > " + shell_quote(dir.file("server.log")) + " 2>&1");
  // Two subscribers to wait for on the depth topic: the server and this test.
  const CliResult stream = run_wisp("stream " + shell_quote(robot) + " --frames " +
                                    std::to_string(kFrames) + " --speed 2 --subscribers 2 --bag " +
                                    shell_quote(dir.file("sent.bag")));
  const int server_rc = wait_for(server_pid, 900);
  ASSERT_EQ(stream.exit_code, 0) << stream.output;
  std::cout << stream.output;
  ASSERT_EQ(server_rc, 0) << read_file(dir.file("server.log"));
  EXPECT_NE(stream.output.find("streamed 300 frames"), std::string::npos) << stream.output;

  // Every frame arrived and paired.
  const auto m = metrics(dir.file("out_server"));
  const auto& bridge = m["sources"]["ros_bridge"];
  EXPECT_EQ(bridge["frames"].get<double>(), kFrames) << bridge.dump();
  EXPECT_EQ(bridge["frames_announced"].get<double>(), kFrames) << bridge.dump();
  EXPECT_EQ(bridge["lost_messages"].get<double>(), 0) << bridge.dump();
  EXPECT_EQ(bridge["unpaired_images"].get<double>(), 0) << bridge.dump();
  EXPECT_EQ(bridge["late_samples"].get<double>(), 0) << bridge.dump();

  // The depth arrived bit-exact: what this node received, decoded, is the simulator's depth.
  std::vector<sensor_msgs::CompressedImage> got;
  {
    std::lock_guard<std::mutex> lock(listener.mu);
    got = listener.depth;
  }
  ASSERT_EQ(got.size(), static_cast<size_t>(kFrames));
  const auto want = simulated_depth(robot, kFrames);
  ASSERT_EQ(want.size(), static_cast<size_t>(kFrames));
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  auto root = std::make_shared<ConfigNode>(parse_config_string("framing: ros", "test"));
  const FoundPlugin& rvl_plugin = loader.find("codec_rvl", PluginKind::kCodec);
  rvl_plugin.descriptor->schema().validate(*root, "codec_rvl");
  auto rvl = loader.create<Codec>(rvl_plugin, Config(root, root.get(), "codec_rvl", 0));
  size_t exact = 0;
  for (size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].format, "16UC1; compressedDepth rvl");
    Image enc;
    enc.format = PixelFormat::kDepth16;
    enc.encoding = "rvl";
    enc.data = std::make_shared<std::vector<uint8_t>>(got[i].data);
    const Image raw = rvl->decode(enc);
    exact += *raw.data == want[i];
  }
  EXPECT_EQ(exact, static_cast<size_t>(kFrames));

  // The same encoded frames run locally (the streamer's recording, no network): same ATE.
  const std::string replay = dir.write(
      "replay.yaml",
      std::string("run: {name: replay, seed: 1}\n"
                  "sources:\n"
                  "  - type: rosbag\n"
                  "    path: sent.bag\n"
                  "    rgbd: {color_topic: /wisp/color, depth_topic: /wisp/depth, color_format: rgb}\n"
                  "    poses: {groundtruth: /wisp/groundtruth}\n") +
          kCodecs +
          "sensors: [{type: vision_orb, inputs: [rgbd]}]\n"
          "estimator: {type: graph, pose: se3, mode: batch}\n"
          "evaluation: {align: se3}\n");
  const CliResult local = run_wisp("run " + shell_quote(replay) + " --quiet --output " +
                                   shell_quote(dir.file("out_local")));
  ASSERT_EQ(local.exit_code, 0) << local.output;
  const auto lm = metrics(dir.file("out_local"));
  ASSERT_TRUE(m["ate_rmse_m"].is_number()) << m.dump(2);
  ASSERT_TRUE(lm["ate_rmse_m"].is_number()) << lm.dump(2);
  const double remote_ate = m["ate_rmse_m"].get<double>();
  const double local_ate = lm["ate_rmse_m"].get<double>();
  std::cout << "ATE remote " << remote_ate << " m, local " << local_ate << " m over "
            << m["matched_poses"] << " / " << lm["matched_poses"] << " poses\n";
  EXPECT_EQ(lm["sources"]["rosbag"]["frames"].get<double>(), kFrames);
  EXPECT_TRUE(std::isfinite(remote_ate));
  EXPECT_NEAR(remote_ate, local_ate, 0.01);
  // The server published its estimate: pose and path counts in its metrics.
  EXPECT_GT(m["sensors"]["ros_publisher"]["poses_published"].get<double>(), 10) << m["sensors"].dump();
}

TEST(RemoteSlamFaults, AServerStartingAfterTheRobotStillGetsEveryFrame) {
  TempDir dir;
  RosMaster& master = process_master();
  if (!master.ok()) GTEST_SKIP() << master.why();
  const std::string robot = dir.write("robot.yaml", robot_config(399));  // 60 frames
  const std::string server = dir.write("server.yaml", server_config(false));
  const pid_t robot_pid = spawn(shell_quote(WISP_EXE) + " stream " + shell_quote(robot) +
                                " --speed 4 > " + shell_quote(dir.file("robot.log")) + " 2>&1");
  std::this_thread::sleep_for(std::chrono::seconds(3));  // the robot is up and waiting
  const CliResult r = run_wisp("run " + shell_quote(server) + " --quiet --output " +
                               shell_quote(dir.file("out")));
  const int robot_rc = wait_for(robot_pid, 300);
  ASSERT_EQ(robot_rc, 0) << read_file(dir.file("robot.log"));
  ASSERT_EQ(r.exit_code, 0) << r.output;
  const nlohmann::json bridge = metrics(dir.file("out"))["sources"]["ros_bridge"];
  EXPECT_EQ(bridge["frames"].get<double>(), 60) << bridge.dump();
  EXPECT_EQ(bridge["frames_announced"].get<double>(), 60) << bridge.dump();
  EXPECT_GT(bridge["poses"].get<double>(), 55) << bridge.dump();
}

// Starts a server (colour raw, depth compressedDepth RVL, no sensors) and publishes `sent`
// tiny frames at t = 50.0, 50.1, ...; frame `spoiled` has its depth message passed through
// `spoil` first. Then the end marker. The server's exit code; its output is in `dir`/out.
int serve_tiny_frames(TempDir& dir, int sent, int spoiled,
                      const std::function<void(std::vector<uint8_t>&)>& spoil) {
  const std::string server = dir.write(
      "server.yaml", server_config(false, "    rgbd: {color_transport: raw}\n"));
  const pid_t server_pid = spawn(shell_quote(WISP_EXE) + " run " + shell_quote(server) +
                                 " --quiet --output " + shell_quote(dir.file("out")) + " > " +
                                 shell_quote(dir.file("server.log")) + " 2>&1");
  if (!ros::isInitialized()) {
    ros::M_string remap;
    ros::init(remap, "wisp_test_listener", ros::init_options::NoSigintHandler);
  }
  ros::NodeHandle nh;
  auto color = nh.advertise<sensor_msgs::Image>("/wisp/color", 100);
  auto depth = nh.advertise<sensor_msgs::CompressedImage>("/wisp/depth", 100);
  auto end = nh.advertise<std_msgs::String>("/wisp/end", 1, true);
  for (int i = 0; i < 200 && (color.getNumSubscribers() == 0 || depth.getNumSubscribers() == 0); ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  if (depth.getNumSubscribers() == 0) {
    ADD_FAILURE() << "the server never subscribed: " << read_file(dir.file("server.log"));
    return wait_for(server_pid, 1);
  }
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  auto root = std::make_shared<ConfigNode>(parse_config_string("framing: ros", "test"));
  const FoundPlugin& rvl_plugin = loader.find("codec_rvl", PluginKind::kCodec);
  rvl_plugin.descriptor->schema().validate(*root, "codec_rvl");
  auto rvl = loader.create<Codec>(rvl_plugin, Config(root, root.get(), "codec_rvl", 0));
  Image d;
  d.width = 8, d.height = 4, d.format = PixelFormat::kDepth16;
  std::vector<uint8_t> px(64);
  for (size_t k = 0; k < px.size(); k += 2) px[k] = static_cast<uint8_t>(k);  // some zeros too
  d.data = std::make_shared<std::vector<uint8_t>>(px);
  const std::vector<uint8_t> good = *rvl->encode(d).data;
  for (int i = 0; i < sent; ++i) {
    const ros::Time t(50.0 + 0.1 * i);
    sensor_msgs::Image c;
    c.header.stamp = t;
    c.width = 8, c.height = 4, c.encoding = "rgb8", c.step = 24;
    c.data.assign(96, static_cast<uint8_t>(i));
    sensor_msgs::CompressedImage z;
    z.header.stamp = t;
    z.format = "16UC1; compressedDepth rvl";
    z.data = good;
    if (i == spoiled) spoil(z.data);
    color.publish(c);
    depth.publish(z);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std_msgs::String e;
  e.data = std::to_string(sent);
  end.publish(e);
  return wait_for(server_pid, 120);
}

TEST(RemoteSlamFaults, ACorruptCompressedFrameIsCountedLostAndTheRunGoesOn) {
  TempDir dir;
  RosMaster& master = process_master();
  if (!master.ok()) GTEST_SKIP() << master.why();
  constexpr int kSent = 10;
  // Cut inside the 20-byte compressedDepth header: the bridge finds the bad framing.
  const int rc = serve_tiny_frames(dir, kSent, 4, [](std::vector<uint8_t>& z) { z.resize(9); });
  ASSERT_EQ(rc, 0) << read_file(dir.file("server.log"));
  const nlohmann::json bridge = metrics(dir.file("out"))["sources"]["ros_bridge"];
  EXPECT_EQ(bridge["lost_messages"].get<double>(), 1) << bridge.dump();
  EXPECT_EQ(bridge["frames"].get<double>(), kSent - 1) << bridge.dump();
  EXPECT_EQ(bridge["unpaired_images"].get<double>(), 1) << bridge.dump();  // its colour image
}

// Well framed (the header is whole) but the RVL payload is cut short: only the codec, in the
// runtime, finds it. A live source's frame is dropped and counted; the others decode.
TEST(RemoteSlamFaults, ACorruptPayloadInAWellFramedFrameIsDroppedCountedAndTheRunGoesOn) {
  TempDir dir;
  RosMaster& master = process_master();
  if (!master.ok()) GTEST_SKIP() << master.why();
  constexpr int kSent = 10;
  const int rc = serve_tiny_frames(dir, kSent, 4, [](std::vector<uint8_t>& z) {
    ASSERT_GT(z.size(), 24u);
    z.resize(24);  // the 20-byte header and 4 bytes of the RVL stream
  });
  const std::string log = read_file(dir.file("server.log"));
  ASSERT_EQ(rc, 0) << log;
  const nlohmann::json m = metrics(dir.file("out"));
  const nlohmann::json& bridge = m["sources"]["ros_bridge"];
  EXPECT_EQ(bridge["lost_messages"].get<double>(), 0) << bridge.dump();
  EXPECT_EQ(bridge["frames"].get<double>(), kSent) << bridge.dump();  // all arrived and paired
  EXPECT_EQ(m["frames_undecodable"].get<double>(), 1) << m.dump(2);
  EXPECT_EQ(m["samples"].get<double>(), kSent - 1) << m.dump(2);  // the others went through
  EXPECT_NE(log.find("stream 'rgbd' at t=50.4 s: dropped an undecodable frame"), std::string::npos)
      << log;
}

}  // namespace
}  // namespace wisp::test
