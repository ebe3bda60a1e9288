// ros_publisher publishes the pose of each sample after the estimator consumed that sample's
// measurements: its stamp and value are the estimate at that sample, not the one before. A
// server (ros_bridge, raw images) turns each frame into a pose fix at x = 0.1·round(t/0.1)
// (the depth_check fixture); this test node sends the frames and records /wisp/pose.
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <ros/ros.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/String.h>

#include <cmath>
#include <mutex>
#include <nlohmann/json.hpp>

#include "live_configs.hpp"
#include "ros_support.hpp"

namespace wisp::test {
namespace {

TEST(RosPublisher, PublishesThePoseOfEachSampleWithItsOwnStampAndValue) {
  TempDir dir;
  RosMaster& master = process_master();
  if (!master.ok()) GTEST_SKIP() << master.why();
  const std::string server = dir.write(
      "server.yaml",
      std::string("plugin_path: [") + WISP_TEST_PLUGIN_DIR + "]\n" +
          "sources:\n"
          "  - type: ros_bridge\n"
          "    idle_timeout_s: 20\n"
          "    rgbd: {color_transport: raw, depth_transport: raw}\n"
          "sensors: [{type: depth_check}, {type: ros_publisher, tf: false, path_every: 1000}]\n"
          "estimator: {type: graph, pose: se3}\n"
          "evaluation: {align: none}\n");
  const pid_t server_pid = spawn(shell_quote(WISP_EXE) + " run " + shell_quote(server) +
                                 " --quiet --output " + shell_quote(dir.file("out")) + " > " +
                                 shell_quote(dir.file("server.log")) + " 2>&1");
  if (!ros::isInitialized()) {
    ros::M_string remap;
    ros::init(remap, "wisp_test_publisher", ros::init_options::NoSigintHandler);
  }
  ros::NodeHandle nh;
  std::mutex mu;
  std::vector<geometry_msgs::PoseStamped> poses;
  auto pose_sub = nh.subscribe<geometry_msgs::PoseStamped>(
      "/wisp/pose", 100, [&](const geometry_msgs::PoseStampedConstPtr& m) {
        std::lock_guard<std::mutex> lock(mu);
        poses.push_back(*m);
      });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  auto color = nh.advertise<sensor_msgs::Image>("/wisp/color", 100);
  auto depth = nh.advertise<sensor_msgs::Image>("/wisp/depth", 100);
  auto end = nh.advertise<std_msgs::String>("/wisp/end", 1, true);
  for (int i = 0; i < 400 && (color.getNumSubscribers() == 0 || depth.getNumSubscribers() == 0 ||
                              pose_sub.getNumPublishers() == 0);
       ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  ASSERT_GT(pose_sub.getNumPublishers(), 0u) << read_file(dir.file("server.log"));
  ASSERT_GT(depth.getNumSubscribers(), 0u) << read_file(dir.file("server.log"));
  constexpr int kSent = 10;
  for (int i = 0; i < kSent; ++i) {
    const ros::Time t(50.0 + 0.1 * i);
    sensor_msgs::Image c, d;
    c.header.stamp = d.header.stamp = t;
    c.width = d.width = 8, c.height = d.height = 4;
    c.encoding = "rgb8", c.step = 24, c.data.assign(96, static_cast<uint8_t>(i));
    d.encoding = "16UC1", d.step = 16, d.data.assign(64, 1);
    color.publish(c);
    depth.publish(d);
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std_msgs::String e;
  e.data = std::to_string(kSent);
  end.publish(e);
  const int rc = wait_for(server_pid, 120);
  ASSERT_EQ(rc, 0) << read_file(dir.file("server.log"));
  spinner.stop();

  const auto m = metrics(dir.file("out"));
  EXPECT_EQ(m["sources"]["ros_bridge"]["frames"].get<double>(), kSent) << m.dump(2);
  std::lock_guard<std::mutex> lock(mu);
  // One pose a frame, the last frame's too (finish() publishes no pose: after_update did).
  ASSERT_EQ(poses.size(), static_cast<size_t>(kSent)) << m["sensors"].dump();
  for (int i = 0; i < kSent; ++i) {
    const double t = 50.0 + 0.1 * i;
    EXPECT_NEAR(poses[i].header.stamp.toSec(), t, 1e-6) << "pose " << i;
    EXPECT_NEAR(poses[i].pose.position.x, 0.1 * std::round(t / 0.1), 1e-3) << "pose " << i;
  }
}

}  // namespace
}  // namespace wisp::test
