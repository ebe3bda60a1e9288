// Capture -> pose over ROS on loopback: this process is the robot. It stamps simulator frames
// with the wall clock at capture, publishes them (JPEG + RVL) at 30 fps to a `wisp run`
// (ros_bridge -> vision_orb -> ros_publisher with a stages topic) and checks what comes back:
// a pose for nearly every frame, carrying that frame's capture stamp, and each frame's stages
// stamped in the order the frame went through the server.
#include <gtest/gtest.h>
#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/CompressedImage.h>
#include <std_msgs/String.h>

#include <cmath>
#include <map>
#include <mutex>
#include <set>
#include <nlohmann/json.hpp>

#include "live_configs.hpp"
#include "loader.hpp"
#include "pair_encoder.hpp"
#include "ros_messages.hpp"
#include "ros_support.hpp"
#include "wisp/codec.hpp"
#include "wisp/live_stages.hpp"
#include "wisp/source.hpp"

namespace wisp::test {
namespace {

constexpr size_t kFrames = 60;

std::vector<RgbdFrame> sim_frames(PluginLoader& loader, size_t n) {
  auto root = std::make_shared<ConfigNode>(parse_config_string(
      "world: {file: " + std::string(WISP_SOURCE_DIR) + "/config/worlds/corridor.yaml, "
      "waypoints: [[31, 5.2], [36.8, 5.2], [36.8, 15.8], [31, 15.8]]}\n"
      "robot: {speed_mps: 0.6, turn_rate_rps: 0.5, laps: 1, max_duration_s: 4}\n"
      "range: {enabled: false}\ncamera: {enabled: true, rate_hz: 30, width: 640, height: 480}\n",
      "test"));
  const FoundPlugin& p = loader.find("sim", PluginKind::kSource);
  p.descriptor->schema().validate(*root, "sim");
  auto sim = loader.create<Source>(p, Config(root, root.get(), "sim", 1));
  std::vector<RgbdFrame> out;
  sim->start();
  while (out.size() < n) {
    auto s = sim->next();
    if (!s) break;
    if (const auto* f = s->as<RgbdFrame>()) out.push_back(*f);
  }
  sim->stop();
  return out;
}

PluginHandle<Codec> make_codec(PluginLoader& loader, const std::string& type, const std::string& yaml) {
  auto root = std::make_shared<ConfigNode>(parse_config_string(yaml, "test"));
  const FoundPlugin& p = loader.find(type, PluginKind::kCodec);
  p.descriptor->schema().validate(*root, type);
  return loader.create<Codec>(p, Config(root, root.get(), type, 0));
}

long long micros(double t) { return std::llround(t * 1e6); }

TEST(RemoteSlamLatency, APoseComesBackForNearlyEveryFrameWithItsCaptureStampAndOrderedStages) {
  TempDir dir;
  RosMaster& master = process_master();
  if (!master.ok()) GTEST_SKIP() << master.why();
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  const std::vector<RgbdFrame> frames = sim_frames(loader, kFrames);
  ASSERT_EQ(frames.size(), kFrames);

  const std::string server = dir.write(
      "server.yaml",
      std::string("run: {name: server, seed: 1}\n"
                  "sources:\n"
                  "  - type: ros_bridge\n"
                  "    idle_timeout_s: 10\n"
                  "    poses: {}\n") +
          kCodecs +
          "sensors:\n"
          "  - {type: vision_orb, inputs: [rgbd]}\n"
          "  - {type: ros_publisher, tf: false, stages_topic: /wisp/pose_stages}\n"
          "estimator: {type: graph, pose: se3, mode: sliding_window}\n"
          "outputs: {plots: false}\n");
  const pid_t server_pid = spawn(shell_quote(WISP_EXE) + " run " + shell_quote(server) +
                                 " --quiet --output " + shell_quote(dir.file("out")) + " > " +
                                 shell_quote(dir.file("server.log")) + " 2>&1");

  if (!ros::isInitialized()) {
    ros::M_string remap;
    ros::init(remap, "wisp_test_robot", ros::init_options::NoSigintHandler);
  }
  ros::NodeHandle nh;
  std::mutex mu;
  std::map<long long, double> pose_back;  // pose stamp (us) -> wall time it came back
  std::map<long long, nlohmann::json> stages;
  size_t poses_heard = 0;
  auto pose_sub = nh.subscribe<geometry_msgs::PoseStamped>(
      "/wisp/pose", 1000, [&](const geometry_msgs::PoseStampedConstPtr& m) {
        std::lock_guard<std::mutex> lock(mu);
        ++poses_heard;
        pose_back.emplace(micros(ros1::to_seconds(m->header.stamp)), live_stages::wall_now());
      });
  auto stages_sub = nh.subscribe<std_msgs::String>(
      "/wisp/pose_stages", 1000, [&](const std_msgs::StringConstPtr& m) {
        auto j = nlohmann::json::parse(m->data);
        const long long k = micros(j["t"].get<double>());
        std::lock_guard<std::mutex> lock(mu);
        stages[k] = std::move(j);
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  auto color = nh.advertise<sensor_msgs::CompressedImage>("/wisp/color", 100);
  auto depth = nh.advertise<sensor_msgs::CompressedImage>("/wisp/depth", 100);
  auto end = nh.advertise<std_msgs::String>("/wisp/end", 1, true);
  for (int i = 0; i < 600 && (depth.getNumSubscribers() == 0 || pose_sub.getNumPublishers() == 0 ||
                              stages_sub.getNumPublishers() == 0);
       ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_GT(depth.getNumSubscribers(), 0u) << read_file(dir.file("server.log"));
  ASSERT_GT(stages_sub.getNumPublishers(), 0u) << read_file(dir.file("server.log"));
  std::this_thread::sleep_for(std::chrono::milliseconds(500));

  auto jpeg = make_codec(loader, "codec_png", "format: jpeg\nquality: 90");
  auto rvl = make_codec(loader, "codec_rvl", "framing: ros");
  ros1::PairEncoder encoder;
  std::vector<double> sent;
  const auto start = std::chrono::steady_clock::now();
  for (size_t i = 0; i < frames.size(); ++i) {
    std::this_thread::sleep_until(start + std::chrono::milliseconds(33 * i));
    const double stamp = std::llround(live_stages::wall_now() * 1e6) * 1e-6;
    auto both = encoder.encode(jpeg.get(), frames[i].color, rvl.get(), frames[i].depth);
    color.publish(ros1::to_compressed_msg(both.color, stamp, "camera"));
    depth.publish(ros1::to_compressed_msg(both.depth, stamp, "camera"));
    sent.push_back(stamp);
  }
  std_msgs::String e;
  e.data = std::to_string(sent.size());
  end.publish(e);
  const int rc = wait_for(server_pid, 120);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  spinner.stop();
  ASSERT_EQ(rc, 0) << read_file(dir.file("server.log"));

  std::lock_guard<std::mutex> lock(mu);
  // Every pose that came back carries the capture stamp of a frame that was sent.
  std::set<long long> sent_keys;
  for (double t : sent) sent_keys.insert(micros(t));
  for (const auto& [k, when] : pose_back) EXPECT_TRUE(sent_keys.count(k)) << "pose stamp " << k;
  EXPECT_EQ(poses_heard, pose_back.size()) << "a frame's pose came back twice";
  size_t posed = 0;
  for (double t : sent) posed += pose_back.count(micros(t));
  EXPECT_GE(posed, static_cast<size_t>(std::ceil(0.95 * kFrames)))
      << posed << " of " << kFrames << " frames got a pose\n" << read_file(dir.file("server.log"));

  // Each frame's stages: in the order the frame went through the server, after its capture.
  size_t checked = 0;
  for (double t : sent) {
    const auto it = stages.find(micros(t));
    if (it == stages.end()) continue;
    const nlohmann::json& j = it->second;
    const double received = j["received"], paired = j["paired"], released = j["released"],
                 handed = j["handed"], updated = j["updated"], published = j["published"];
    EXPECT_GT(received, t) << j.dump();
    EXPECT_LE(received, paired) << j.dump();
    EXPECT_LE(paired, released) << j.dump();
    EXPECT_LE(released, handed) << j.dump();
    EXPECT_LE(handed, updated) << j.dump();
    EXPECT_LE(updated, published) << j.dump();
    EXPECT_GT(j["tracking_ms"].get<double>(), 0) << j.dump();
    EXPECT_GE(j["mapping_ms"].get<double>(), 0) << j.dump();
    // The stages of the step fit in it: tracking and mapping happened between hand-over and update.
    EXPECT_LE(j["tracking_ms"].get<double>() + j["mapping_ms"].get<double>(),
              1000 * (updated - handed) + 0.5) << j.dump();
    const auto back = pose_back.find(micros(t));
    if (back != pose_back.end()) {
      EXPECT_TRUE(j["pose"].get<bool>()) << j.dump();
      EXPECT_GE(back->second, updated) << j.dump();  // (it may beat `published`: sent inside publish())
    }
    ++checked;
  }
  EXPECT_GE(checked, static_cast<size_t>(std::ceil(0.95 * kFrames))) << checked << " frames had stages";
  const auto m = metrics(dir.file("out"));
  EXPECT_EQ(m["sources"]["ros_bridge"]["frames"].get<double>(), kFrames) << m["sources"].dump();
  EXPECT_EQ(m["sensors"]["ros_publisher"]["stages_published"].get<double>(), kFrames) << m["sensors"].dump();
}

}  // namespace
}  // namespace wisp::test
