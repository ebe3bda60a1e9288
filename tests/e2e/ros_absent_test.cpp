// Without the ROS bridge (WISP_WITH_ROS=OFF, the default), its commands say how to get it and
// exit with the usage code instead of failing obscurely. tests/ros covers the bridge itself.
#include <gtest/gtest.h>

#include <filesystem>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

bool ros_built() {
  return std::filesystem::exists(std::string(WISP_BUILD_PLUGIN_DIR) + "/wisp_plugin_rosbag.so");
}

TEST(WithoutRos, EvalFormatBagIsAUsageErrorThatSaysHowToBuildIt) {
  if (ros_built()) GTEST_SKIP() << "built with ROS: tests/ros runs wisp eval --format bag";
  const CliResult r =
      run_wisp("eval --format bag --ref-topic groundtruth --est-topic ORB-SLAM robot.bag");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("built without ROS"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("-DWISP_WITH_ROS=ON"), std::string::npos) << r.output;
}

TEST(WithoutRos, StreamIsAUsageErrorThatSaysHowToBuildIt) {
  if (ros_built()) GTEST_SKIP() << "built with ROS: tests/ros runs wisp stream";
  const CliResult r = run_wisp("stream config/sim_corridor.yaml");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("built without ROS"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace wisp::test
