#pragma once
// The run configs of the live ROS tests: the robot (`wisp stream` of the simulator) and the
// server (`wisp run` with the ros_bridge source), and reading a run's metrics.
#include <nlohmann/json.hpp>
#include <string>

#include "wisp_cli.hpp"

namespace wisp::test {

// 20 s of the corridor's south-east corner at 15 Hz: a straight leg, a turn, a straight leg.
inline std::string robot_config(int seconds_x100 = 1999) {
  return "run: {name: robot, seed: 1}\n"
         "sources:\n"
         "  - type: sim\n"
         "    world:\n"
         "      file: " + std::string(WISP_SOURCE_DIR) + "/config/worlds/corridor.yaml\n"
         "      waypoints: [[31, 5.2], [36.8, 5.2], [36.8, 15.8], [31, 15.8]]\n"
         "    robot: {speed_mps: 0.6, turn_rate_rps: 0.5, laps: 1, max_duration_s: " +
         std::to_string(seconds_x100 / 100.0) + "}\n"
         "    range: {enabled: false}\n"
         "    groundtruth: {rate_hz: 15}\n"
         "    camera: {enabled: true, rate_hz: 15, width: 640, height: 480}\n"
         "sensors: [{type: vision_orb, inputs: [rgbd]}]\n"
         "estimator: {type: graph, pose: se3, mode: batch}\n"
         "evaluation: {align: se3}\n";
}

inline const char* kCodecs =
    "codecs:\n"
    "  - {type: codec_rvl}\n"
    "  - {type: codec_png, name: jpeg, format: jpeg}\n";

inline std::string server_config(bool vision, const std::string& source_extra = "") {
  return std::string("run: {name: server, seed: 1}\n"
                     "sources:\n"
                     "  - type: ros_bridge\n"
                     "    idle_timeout_s: 20\n") +
         source_extra + kCodecs +
         (vision ? "sensors: [{type: vision_orb, inputs: [rgbd]}, {type: ros_publisher}]\n"
                 : "sensors: []\n") +
         "estimator: {type: graph, pose: se3, mode: batch}\n"
         "evaluation: {align: se3}\n";
}

inline nlohmann::json metrics(const std::string& dir) {
  return nlohmann::json::parse(read_file(dir + "/metrics.json"));
}

}  // namespace wisp::test
