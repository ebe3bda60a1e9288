#include "ros_bridge_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::ros1 {
namespace {

const OptionBinding<RosCameraOptions>& camera_binding() {
  using O = RosCameraOptions;
  static const auto b = OptionBinding<O>()
      .number("camera.fx", "px", 1e-6, 1e7, "Focal length (ROS default camera).",
              [](O& o) -> double& { return o.fx; })
      .number("camera.fy", "px", 1e-6, 1e7, "Focal length.", [](O& o) -> double& { return o.fy; })
      .number("camera.cx", "px", "Principal point.", [](O& o) -> double& { return o.cx; })
      .number("camera.cy", "px", "Principal point.", [](O& o) -> double& { return o.cy; })
      .integer("camera.width", "px", 1, 32768,
               "Image width in the intrinsics when the message does not say (compressed colour).",
               [](O& o) -> int& { return o.width; })
      .integer("camera.height", "px", 1, 32768, "Image height, likewise.",
               [](O& o) -> int& { return o.height; });
  return b;
}

// Long by design: the options' table, one binding a key; split, the table would scatter.
const OptionBinding<RosBridgeSourceOptions>& bridge_binding() {
  using O = RosBridgeSourceOptions;
  static const auto b = OptionBinding<O>()
      .text("node_name", "Name of this process's ROS node (one node a process).",
            [](O& o) -> std::string& { return o.node_name; })
      .number("master_timeout_s", "s", 0, 1e6,
              "How long start() waits for the master at ROS_MASTER_URI.",
              [](O& o) -> double& { return o.master_timeout_s; })
      .number("start_timeout_s", "s", 0, 1e6,
              "How long to wait for the robot's first message; the run ends empty after it.",
              [](O& o) -> double& { return o.start_timeout_s; })
      .number("idle_timeout_s", "s", 0, 1e6,
              "The run ends when no message arrived for this long after the first (0: never).",
              [](O& o) -> double& { return o.idle_timeout_s; })
      .text("end_topic",
            "std_msgs/String end marker of `wisp stream` (its data: the number of frames sent). "
            "Empty: no marker; the run ends on idle_timeout_s or max_frames.",
            [](O& o) -> std::string& { return o.end_topic; })
      .integer("max_frames", "frames", 0, 1e9, "End after this many frames (0: no limit).",
               [](O& o) -> int& { return o.max_frames; })
      .integer("queue_size", "messages", 1, 1e6,
               "Subscriber queue of each topic; a full queue drops the oldest (counted as lost by "
               "the end marker's count).",
               [](O& o) -> int& { return o.queue_size; })
      .number("reorder_s", "s", 0, 60,
              "Deadline of the time ordering, in message time: a sample is released as soon as "
              "every input with a publisher (colour, each pose topic, WiFi) has delivered "
              "something as new, or once the newest colour or pose message is this much newer (a "
              "silent or slow input holds the others at most this long; a WiFi stamp does not "
              "set this clock). A sample older than one already released is late: a WiFi scan "
              "is handed on (the estimators take it out of order), a frame or pose dropped; both "
              "counted (metrics `late_wifi_passed`, `late_samples`).",
              [](O& o) -> double& { return o.reorder_s; })
      .text("rgbd.color_topic", "Colour images; empty: no RGB-D stream.",
            [](O& o) -> std::string& { return o.color_topic; })
      .choice("rgbd.color_transport", {"raw", "compressed"},
              "raw (sensor_msgs/Image) or compressed (CompressedImage, jpeg or png).",
              [](O& o) -> std::string& { return o.color_transport; })
      .text("rgbd.depth_topic", "Depth images; empty: colour only.",
            [](O& o) -> std::string& { return o.depth_topic; })
      .choice("rgbd.depth_transport", {"raw", "compressedDepth"},
              "raw (sensor_msgs/Image 16UC1/32FC1) or compressedDepth (CompressedImage "
              "\"16UC1; compressedDepth rvl|png\").",
              [](O& o) -> std::string& { return o.depth_transport; })
      .text("rgbd.stream", "Name of the RgbdFrame stream.",
            [](O& o) -> std::string& { return o.rgbd_stream; })
      .number("rgbd.max_dt_s", "s", 0, 10,
              "Colour and depth pair when their stamps differ by less than this.",
              [](O& o) -> double& { return o.rgbd_max_dt_s; })
      .number("rgbd.depth_unit_m", "m", 1e-9, 10, "Metres per 16-bit depth unit (ROS: millimetres).",
              [](O& o) -> double& { return o.depth_unit_m; })
      .choice("rgbd.color_format", {"bgr", "rgb"},
              "Pixel order compressed colour is decoded to: rgb or bgr.",
              [](O& o) -> std::string& { return o.color_format; })
      .part(camera_binding(), [](O& o) -> RosCameraOptions& { return o.camera; })
      .structured("poses", ValueType::kMap, "{groundtruth: /wisp/groundtruth}", "",
                  "Pose streams as `stream: topic` (geometry_msgs/PoseStamped), yielded as "
                  "GroundTruthSample.")
      .text("wifi.topic", "WiFi scans (std_msgs/String JSON, see README.md); empty: none.",
            [](O& o) -> std::string& { return o.wifi_topic; })
      .text("wifi.stream", "Name of the WifiScan stream.",
            [](O& o) -> std::string& { return o.wifi_stream; });
  return b;
}

// Long by design: the options' table, one binding a key; split, the table would scatter.
const OptionBinding<RosbagSourceOptions>& bag_binding() {
  using O = RosbagSourceOptions;
  static const auto b = OptionBinding<O>()
      .path("path", "The ROS 1 bag (format 2.0) to play.",
            [](O& o) -> std::string& { return o.path; })
      .required()
      .choice("time", {"header", "record"},
              "Sample time: `header` (the message's header.stamp, as evo and the robot's clock "
              "say) or `record` (when the bag recorded it). WiFi JSON has no header: `header` "
              "takes its \"t\" when present, else the record time.",
              [](O& o) -> std::string& { return o.time; })
      .text("rgbd.color_topic",
            "Colour images: sensor_msgs/Image (rgb8, bgr8, mono8) or CompressedImage (jpeg, "
            "png). Empty: no RGB-D stream.",
            [](O& o) -> std::string& { return o.color_topic; })
      .text("rgbd.depth_topic",
            "Depth images: sensor_msgs/Image (16UC1, 32FC1) or CompressedImage "
            "(\"16UC1; compressedDepth rvl\" or \"... png\"). Empty: colour only.",
            [](O& o) -> std::string& { return o.depth_topic; })
      .text("rgbd.stream", "Name of the RgbdFrame stream.",
            [](O& o) -> std::string& { return o.rgbd_stream; })
      .number("rgbd.max_dt_s", "s", 0, 10,
              "Colour and depth are paired when their times differ by less than this (nearest "
              "first); unpaired images are dropped and counted (metric `unpaired_images`).",
              [](O& o) -> double& { return o.rgbd_max_dt_s; })
      .number("rgbd.depth_unit_m", "m", 1e-9, 10,
              "Metres per 16-bit depth unit (ROS: millimetres). 32FC1 depth is converted to it.",
              [](O& o) -> double& { return o.depth_unit_m; })
      .choice("rgbd.color_format", {"bgr", "rgb"},
              "Pixel order compressed colour is decoded to: bgr (kBgr8) or rgb (kRgb8). Raw "
              "images keep their own.",
              [](O& o) -> std::string& { return o.color_format; })
      .part(camera_binding(), [](O& o) -> RosCameraOptions& { return o.camera; })
      .structured("poses", ValueType::kMap, "{}", "",
                  "Pose streams as `stream: topic` (PoseStamped, PoseWithCovarianceStamped or "
                  "Odometry), yielded as GroundTruthSample; e.g. {groundtruth: /groundtruth}. "
                  "The run evaluates against `evaluation.groundtruth_streams` (default "
                  "[groundtruth]).")
      .text("wifi.topic",
            "WiFi scans: std_msgs/String holding the JSON of README.md. Empty: none.",
            [](O& o) -> std::string& { return o.wifi_topic; })
      .text("wifi.stream", "Name of the WifiScan stream.",
            [](O& o) -> std::string& { return o.wifi_stream; })
      .number("speed", "", 0, 1e6,
              "0: samples go as fast as the run takes them. X > 0: a sample is handed out no "
              "earlier than its time after the first sample's, divided by X, as a robot's stream "
              "would arrive (1: real rate); with ros_publisher's stages_topic, each frame's "
              "stages count from when it was due. The results do not depend on it.",
              [](O& o) -> double& { return o.speed; });
  return b;
}

// Long by design: the options' table, one binding a key; split, the table would scatter.
const OptionBinding<RosPublisherOptions>& publisher_binding() {
  using O = RosPublisherOptions;
  static const auto b = OptionBinding<O>()
      .text("node_name",
            "Name of this process's ROS node (shared with a ros_bridge source in the same run).",
            [](O& o) -> std::string& { return o.node_name; })
      .number("master_timeout_s", "s", 0, 1e6, "How long start() waits for the master.",
              [](O& o) -> double& { return o.master_timeout_s; })
      .text("pose_topic",
            "PoseStamped of each sample's pose, stamped with the sample's time, as soon as the "
            "sample is processed: every tracked frame's, not only the keyframes the graph keeps.",
            [](O& o) -> std::string& { return o.pose_topic; })
      .text("stages_topic",
            "std_msgs/String JSON a frame, right after its pose: the wall-clock stamps of its way "
            "through the server (read off the socket, paired, released by the ordering, handed "
            "to the run, estimate updated, pose published) and the tracker's tracking and "
            "in-line mapping ms, for measuring capture -> pose latency (bench_ros_pose_latency). "
            "Empty: off, and nothing is recorded.",
            [](O& o) -> std::string& { return o.stages_topic; })
      .number("wait_subscribers_s", "s", 0, 1e6,
              "start() waits up to this long for a subscriber to pose_topic (and stages_topic "
              "when set), so a run that starts at once (a bag) loses no pose to a listener still "
              "connecting; 0: no wait.",
              [](O& o) -> double& { return o.wait_subscribers_s; })
      .text("tracked_sensor",
            "The sensor instance whose RelativePoses carry the pose from one frame to the next "
            "between the estimator's own poses (empty: the first that emits one).",
            [](O& o) -> std::string& { return o.tracked_sensor; })
      .text("path_topic", "nav_msgs/Path of the trajectory.",
            [](O& o) -> std::string& { return o.path_topic; })
      .text("map_topic", "visualization_msgs/MarkerArray of the landmarks (APs, beacons).",
            [](O& o) -> std::string& { return o.map_topic; })
      .text("map_frame", "Frame of every published pose.",
            [](O& o) -> std::string& { return o.map_frame; })
      .text("base_frame", "Child frame of the tf transform.",
            [](O& o) -> std::string& { return o.base_frame; })
      .flag("tf", "Also publish map_frame -> base_frame on /tf.",
            [](O& o) -> bool& { return o.tf; })
      .integer("path_every", "samples", 1, 1e9,
               "Publish the Path and the MarkerArray every this many accepted samples (and at "
               "the end); the pose and tf go out on every one.",
               [](O& o) -> int& { return o.path_every; });
  return b;
}

}  // namespace

CameraIntrinsics RosCameraOptions::intrinsics() const {
  CameraIntrinsics k;
  k.fx = fx;
  k.fy = fy;
  k.cx = cx;
  k.cy = cy;
  k.width = width;
  k.height = height;
  return k;
}

Schema ros_bridge_source_schema() { return bridge_binding().schema(); }
Schema rosbag_source_schema() { return bag_binding().schema(); }
Schema ros_publisher_schema() { return publisher_binding().schema(); }

RosBridgeSourceOptions read_ros_bridge_source_options(const Config& c) {
  return bridge_binding().read(c);
}
RosbagSourceOptions read_rosbag_source_options(const Config& c) { return bag_binding().read(c); }
RosPublisherOptions read_ros_publisher_options(const Config& c) {
  return publisher_binding().read(c);
}

}  // namespace wisp::ros1
