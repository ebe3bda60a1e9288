// Network faults of remote RGB-D SLAM over ROS on loopback, mid-stream: the master restarts,
// and the robot's TCP connections drop. The run must go on to its end, the frames after the
// fault must arrive, and every frame the robot announced is either received or counted
// missing (`frames + frames_missing == frames_announced`).
#include <gtest/gtest.h>
#include <ros/master.h>
#include <ros/ros.h>
#include <sensor_msgs/CompressedImage.h>
#include <std_msgs/String.h>

#include <atomic>
#include <cmath>
#include <iostream>
#include <nlohmann/json.hpp>

#include "live_configs.hpp"
#include "ros_support.hpp"

namespace wisp::test {
namespace {

void ensure_test_node() {
  if (!ros::isInitialized()) {
    ros::M_string remap;
    ros::init(remap, "wisp_test_faults", ros::init_options::NoSigintHandler);
  }
}

// Polls `done` every 50 ms for up to `limit_s` (a bound on waiting, not a measured time).
template <typename F>
bool eventually(F&& done, double limit_s) {
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  while (std::chrono::steady_clock::now() < deadline) {
    if (done()) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return done();
}

// Whether the master lists `node` as a publisher (`publisher`) or subscriber of `topic`.
bool master_lists(const std::string& topic, const std::string& node, bool publisher) {
  XmlRpc::XmlRpcValue req, res, state;
  req[0] = ros::this_node::getName();
  if (!ros::master::execute("getSystemState", req, res, state, false)) return false;
  XmlRpc::XmlRpcValue& list = state[publisher ? 0 : 1];  // [[topic, [node, ...]], ...]
  for (int i = 0; i < list.size(); ++i) {
    if (static_cast<std::string>(list[i][0]) != topic) continue;
    for (int k = 0; k < list[i][1].size(); ++k)
      if (static_cast<std::string>(list[i][1][k]) == node) return true;
  }
  return false;
}

// The robot streams 300 simulator frames (20 s at 15 Hz: a leg, the turn, a leg) at twice
// the real rate to a server running vision_orb.
struct LiveRun {
  TempDir dir;
  pid_t server = -1, robot = -1;

  void start(const std::string& server_extra) {
    const std::string robot_yaml = dir.write("robot.yaml", robot_config(1999));
    const std::string server_yaml = dir.write("server.yaml", server_config(true, server_extra));
    server = spawn(shell_quote(WISP_EXE) + " run " + shell_quote(server_yaml) +
                   " --quiet --output " + shell_quote(dir.file("out")) + " > " +
                   shell_quote(dir.file("server.log")) + " 2>&1");
    robot = spawn("exec " + shell_quote(WISP_EXE) + " stream " + shell_quote(robot_yaml) +
                  " --speed 2 > " + shell_quote(dir.file("robot.log")) + " 2>&1");
  }
  // Waits for both; false (with a failure naming the logs) when either failed.
  bool finish() {
    const int robot_rc = wait_for(robot, 600);
    const int server_rc = wait_for(server, 600);
    std::cout << read_file(dir.file("robot.log"));
    EXPECT_EQ(robot_rc, 0) << read_file(dir.file("robot.log"));
    EXPECT_EQ(server_rc, 0) << read_file(dir.file("server.log"));
    return robot_rc == 0 && server_rc == 0;
  }
  nlohmann::json result() { return metrics(dir.file("out")); }
};

// Every announced frame received or counted; the run's estimate is usable.
void expect_accounted(const nlohmann::json& m) {
  const auto& bridge = m["sources"]["ros_bridge"];
  std::cout << "ros_bridge " << bridge.dump() << "\nATE " << m["ate_rmse_m"] << " m\n";
  ASSERT_GT(bridge["frames_announced"].get<double>(), 100) << bridge.dump();
  EXPECT_EQ(bridge["frames"].get<double>() + bridge["frames_missing"].get<double>(),
            bridge["frames_announced"].get<double>())
      << bridge.dump();
  ASSERT_TRUE(m["ate_rmse_m"].is_number()) << m.dump(2);
  EXPECT_TRUE(std::isfinite(m["ate_rmse_m"].get<double>()));
}

TEST(RemoteSlamFaults, AMasterRestartMidStreamLosesNoFrameAndTheTopicsRegisterAgain) {
  RosMaster& master = process_master();
  if (!master.ok()) GTEST_SKIP() << master.why();
  ensure_test_node();
  LiveRun run;
  // The server also listens on a WiFi topic the robot does not publish: only this test's
  // publisher, which appears after the restart, can reach it.
  run.start("    wifi: {topic: /wisp/late_wifi}\n");
  ros::NodeHandle nh;
  std::atomic<size_t> before{0};
  auto early = nh.subscribe<sensor_msgs::CompressedImage>(
      "/wisp/color", 100, [&](const sensor_msgs::CompressedImageConstPtr&) { ++before; });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ASSERT_TRUE(eventually([&] { return before >= 30; }, 120)) << read_file(run.dir.file("robot.log"));

  ASSERT_TRUE(master.restart()) << master.why();
  // Both nodes notice the new master does not know them and register their topics again.
  EXPECT_TRUE(eventually([] { return master_lists("/wisp/depth", "/wisp_robot", true); }, 30));
  EXPECT_TRUE(eventually([] { return master_lists("/wisp/depth", "/wisp_server", false); }, 30));
  // A node that starts after the restart finds the robot's frames through the new master ...
  std::atomic<size_t> late_depth{0};
  auto late = nh.subscribe<sensor_msgs::CompressedImage>(
      "/wisp/depth", 100, [&](const sensor_msgs::CompressedImageConstPtr&) { ++late_depth; });
  EXPECT_TRUE(eventually([&] { return late_depth > 0; }, 30));
  // ... and the server: a WiFi scan from a publisher that did not exist before the restart.
  auto wifi = nh.advertise<std_msgs::String>("/wisp/late_wifi", 1, true);
  EXPECT_TRUE(eventually([&] { return wifi.getNumSubscribers() > 0; }, 30));
  std_msgs::String scan;
  scan.data = R"({"t": 1000, "readings": [{"bssid": "aa:bb:cc:dd:ee:ff", "rssi_dbm": -60}]})";
  wifi.publish(scan);

  if (!run.finish()) return;
  spinner.stop();
  const auto m = run.result();
  expect_accounted(m);
  const auto& bridge = m["sources"]["ros_bridge"];
  // Connections made before the restart never needed the master: nothing was lost.
  EXPECT_EQ(bridge["frames_missing"].get<double>(), 0) << bridge.dump();
  // The server's two plugins each watch the master; one of them registered the topics again.
  EXPECT_GE(bridge["master_reregistrations"].get<double>() +
                m["sensors"]["ros_publisher"]["master_reregistrations"].get<double>(),
            1)
      << bridge.dump() << m["sensors"]["ros_publisher"].dump();
  EXPECT_EQ(bridge["wifi_scans"].get<double>(), 1) << bridge.dump();
  EXPECT_GT(late_depth.load(), 0u);
}

TEST(RemoteSlamFaults, ADroppedConnectionMidStreamReconnectsAndCountsTheFramesLost) {
  RosMaster& master = process_master();
  if (!master.ok()) GTEST_SKIP() << master.why();
  int ss_status = -1;
  shell_output("ss -V >/dev/null 2>&1", &ss_status);
  if (ss_status != 0) GTEST_SKIP() << "needs `ss` (iproute2) to drop a live TCP connection";
  LiveRun run;
  run.start("");
  // The robot's ports (XML-RPC, TCPROS) and the server connected to them.
  std::vector<int> ports;
  ASSERT_TRUE(eventually(
      [&] {
        ports = listening_ports(run.robot);
        return ports.size() >= 2;
      },
      60))
      << read_file(run.dir.file("robot.log"));
  std::string connected;
  for (int p : ports) connected += (connected.empty() ? "" : " or ") + std::string("dport = :") + std::to_string(p);
  const std::string established = "ss -tnH state established dst 127.0.0.1 '( " + connected + " )'";
  ASSERT_TRUE(eventually([&] { return !shell_output(established).empty(); }, 120));
  // About a third of the way into the stream, as this node counts the robot's frames.
  ensure_test_node();
  ros::NodeHandle nh;
  std::atomic<size_t> seen{0};
  auto color = nh.subscribe<sensor_msgs::CompressedImage>(
      "/wisp/color", 100, [&](const sensor_msgs::CompressedImageConstPtr&) { ++seen; });
  ros::AsyncSpinner spinner(1);
  spinner.start();
  ASSERT_TRUE(eventually([&] { return seen >= 80; }, 120)) << read_file(run.dir.file("robot.log"));
  const int dropped = drop_connections_to(ports);
  if (dropped == 0) {
    run.finish();
    GTEST_SKIP() << "`ss -K` destroyed no socket: this kernel lacks INET_DIAG_DESTROY "
                    "(CONFIG_INET_DIAG_DESTROY) or we are not root, so a connection cannot be "
                    "dropped mid-run here";
  }
  std::cout << "dropped " << dropped << " connection(s) to the robot's ports\n";
  if (!run.finish()) return;
  spinner.stop();
  const auto m = run.result();
  expect_accounted(m);
  const auto& bridge = m["sources"]["ros_bridge"];
  // The subscriber reconnected: the frames after the drop (two thirds of them) arrived.
  EXPECT_GT(bridge["frames"].get<double>(), 0.5 * bridge["frames_announced"].get<double>())
      << bridge.dump();
}

}  // namespace
}  // namespace wisp::test
