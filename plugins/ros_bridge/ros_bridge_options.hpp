#pragma once
// Every key of the ROS 1 bridge's three plugins, declared once (wisp/option_binding.hpp): the
// live source (ros_bridge), the bag source (rosbag) and the publisher (ros_publisher). The
// defaults are the structs'.
#include <cstdint>
#include <string>

#include "wisp/config.hpp"
#include "wisp/sample.hpp"

namespace wisp::ros1 {

/// The colour camera's intrinsics when the messages do not carry them (compressed colour):
/// ROS's default camera.
struct RosCameraOptions {
  double fx = 525, fy = 525, cx = 319.5, cy = 239.5;
  int width = 640, height = 480;
  CameraIntrinsics intrinsics() const;
};

struct RosBridgeSourceOptions {
  std::string node_name = "wisp_server";
  double master_timeout_s = 10;
  double start_timeout_s = 60;
  double idle_timeout_s = 5;
  std::string end_topic = "/wisp/end";
  int max_frames = 0;  ///< 0: no limit
  int queue_size = 2000;
  double reorder_s = 0.5;
  std::string color_topic = "/wisp/color";
  std::string color_transport = "compressed";  ///< raw or compressed
  std::string depth_topic = "/wisp/depth";
  std::string depth_transport = "compressedDepth";  ///< raw or compressedDepth
  std::string rgbd_stream = "rgbd";
  double rgbd_max_dt_s = 0.02;
  double depth_unit_m = 0.001;
  std::string color_format = "rgb";
  RosCameraOptions camera;
  // `poses` (stream: topic) is read by the source itself.
  std::string wifi_topic = "/wisp/wifi";
  std::string wifi_stream = "wifi";
};

struct RosbagSourceOptions {
  std::string path;  ///< required
  std::string time = "header";  ///< header or record
  std::string color_topic, depth_topic;
  std::string rgbd_stream = "rgbd";
  double rgbd_max_dt_s = 0.02;
  double depth_unit_m = 0.001;
  std::string color_format = "bgr";
  RosCameraOptions camera;
  // `poses` (stream: topic) is read by the source itself.
  std::string wifi_topic;
  std::string wifi_stream = "wifi";
  double speed = 0;
};

struct RosPublisherOptions {
  std::string node_name = "wisp_server";
  double master_timeout_s = 10;
  std::string pose_topic = "/wisp/pose";
  std::string stages_topic;
  double wait_subscribers_s = 0;
  std::string tracked_sensor;
  std::string path_topic = "/wisp/path";
  std::string map_topic = "/wisp/aps";
  std::string map_frame = "map";
  std::string base_frame = "base_link";
  bool tf = true;
  int path_every = 30;
};

Schema ros_bridge_source_schema();
Schema rosbag_source_schema();
Schema ros_publisher_schema();
/// Each reads a validated config section.
RosBridgeSourceOptions read_ros_bridge_source_options(const Config& config);
RosbagSourceOptions read_rosbag_source_options(const Config& config);
RosPublisherOptions read_ros_publisher_options(const Config& config);

}  // namespace wisp::ros1
