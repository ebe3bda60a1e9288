// ros_publisher: publishes what the estimator knows, as a ROS node would: each sample's pose
// (geometry_msgs/PoseStamped; every tracked frame's), the optimised trajectory
// (nav_msgs/Path), the landmark/AP map (visualization_msgs/MarkerArray: a sphere and a text
// label per AP) and the tf transform map_frame -> base_frame. A sensor plugin that adds no
// measurements: it publishes in after_update(), so the pose of a sample is the estimate after
// that sample's measurements.
#include <geometry_msgs/PoseStamped.h>
#include <nav_msgs/Path.h>
#include <ros/ros.h>
#include <std_msgs/String.h>
#include <tf2_msgs/TFMessage.h>
#include <visualization_msgs/MarkerArray.h>

#include <chrono>
#include <cstdio>
#include <memory>
#include <thread>

#include "frame_poses.hpp"
#include "ros_bridge_options.hpp"
#include "ros_messages.hpp"
#include "master_watchdog.hpp"
#include "ros_node.hpp"
#include "wisp/live_stages.hpp"
#include "wisp/sensor.hpp"

namespace wisp::ros1 {

class RosPublisher : public Sensor {
 public:
  static Schema schema() { return ros_publisher_schema(); }

  explicit RosPublisher(const Config& c) : RosPublisher(read_ros_publisher_options(c)) {}

  explicit RosPublisher(const RosPublisherOptions& o) : o_(o), frames_(o.tracked_sensor) {}

  void start() override {
    ensure_node(o_.node_name, o_.master_timeout_s);
    nh_ = std::make_unique<ros::NodeHandle>();
    pose_pub_ = nh_->advertise<geometry_msgs::PoseStamped>(o_.pose_topic, 100, true);
    path_pub_ = nh_->advertise<nav_msgs::Path>(o_.path_topic, 2, true);
    map_pub_ = nh_->advertise<visualization_msgs::MarkerArray>(o_.map_topic, 2, true);
    if (o_.tf) tf_pub_ = nh_->advertise<tf2_msgs::TFMessage>("/tf", 100);
    if (!o_.stages_topic.empty()) {
      stages_pub_ = nh_->advertise<std_msgs::String>(o_.stages_topic, 100);
      live_stages::set_enabled(true);
    }
    const auto deadline = std::chrono::steady_clock::now() +
                          std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                              std::chrono::duration<double>(o_.wait_subscribers_s));
    while (std::chrono::steady_clock::now() < deadline &&
           (pose_pub_.getNumSubscribers() == 0 ||
            (!o_.stages_topic.empty() && stages_pub_.getNumSubscribers() == 0)))
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
    watchdog_ = std::make_unique<MasterWatchdog>();
  }

  void stop() override {
    if (!o_.stages_topic.empty()) live_stages::set_enabled(false);
    if (watchdog_) reregistrations_ = watchdog_->reregistrations();
    watchdog_.reset();
    nh_.reset();
  }

  bool accepts(const Sample&) const override { return true; }

  void process(const Sample&, const Estimator&, SensorOutput&) override {}

  void observe(const std::string& from, const Measurement& m) override { frames_.observe(from, m); }

  // The sample's own pose: the estimator's at its time, or between the graph's keyframes the
  // last pose composed with the tracker's motion for this frame (frame_poses.hpp).
  void after_update(const Sample& sample, const Estimator& estimator) override {
    const double updated = live_stages::wall_now();
    const auto p = frames_.at(sample.t, estimator);
    const bool posed = p && p->t != last_t_;
    if (p) publish_pose(*p);
    // When publish() returned: roscpp may have sent the pose, and the listener got it, before.
    if (!o_.stages_topic.empty() && sample.as<RgbdFrame>())
      publish_stages(sample.t, posed, updated, live_stages::wall_now());
    if (++samples_ % static_cast<size_t>(o_.path_every) == 0) publish_path_and_map(estimator);
  }

  // Each sample's pose went out in its after_update(): the last Path and map are what is left.
  void finish(const Estimator& estimator, SensorOutput&) override { publish_path_and_map(estimator); }

  Metrics metrics() const override {
    return {{"poses_published", static_cast<double>(poses_)},
            {"paths_published", static_cast<double>(paths_)},
            {"stages_published", static_cast<double>(stages_published_)},
            {"master_reregistrations",
             static_cast<double>(watchdog_ ? watchdog_->reregistrations() : reregistrations_)}};
  }

 private:
  geometry_msgs::PoseStamped stamped(const StampedPose& p) const {
    geometry_msgs::PoseStamped m;
    fill(p, m);
    return m;
  }
  void fill(const StampedPose& p, geometry_msgs::PoseStamped& m) const {
    m.header.stamp = to_ros_time(p.t);
    m.header.frame_id = o_.map_frame;  // assigning into a kept message reuses its string
    m.pose = to_pose_msg(p.pose);
  }

  // The pose and tf messages are kept and refilled, so a frame allocates nothing of ours
  // (roscpp still serialises each into a buffer of its own).
  void publish_pose(const StampedPose& p) {
    if (p.t == last_t_) return;
    last_t_ = p.t;
    fill(p, pose_msg_);
    pose_pub_.publish(pose_msg_);
    ++poses_;
    if (!o_.tf) return;
    if (tf_msg_.transforms.empty()) tf_msg_.transforms.resize(1);
    geometry_msgs::TransformStamped& tf = tf_msg_.transforms[0];
    tf.header.stamp = pose_msg_.header.stamp;
    tf.header.frame_id = o_.map_frame;
    tf.child_frame_id = o_.base_frame;
    tf.transform.translation.x = p.pose.t.x();
    tf.transform.translation.y = p.pose.t.y();
    tf.transform.translation.z = p.pose.t.z();
    tf.transform.rotation = pose_msg_.pose.orientation;
    tf_pub_.publish(tf_msg_);
  }

  // One frame's stages as JSON; a debug topic for the latency bench, so a string is fine.
  void publish_stages(double t, bool posed, double updated, double published) {
    const auto st = live_stages::take(t).value_or(live_stages::Stamps{});
    char text[512];
    std::snprintf(text, sizeof text,
                  "{\"t\": %.9f, \"pose\": %s, \"received\": %.6f, \"paired\": %.6f, "
                  "\"released\": %.6f, \"handed\": %.6f, \"tracking_ms\": %.3f, "
                  "\"mapping_ms\": %.3f, \"keyframe\": %s, \"updated\": %.6f, \"published\": %.6f}",
                  t, posed ? "true" : "false", st[live_stages::kReceived], st[live_stages::kPaired],
                  st[live_stages::kReleased], st[live_stages::kHanded], st[live_stages::kTrackingMs],
                  st[live_stages::kMappingMs], st[live_stages::kKeyframe] > 0 ? "true" : "false",
                  updated, published);
    stages_msg_.data = text;
    stages_pub_.publish(stages_msg_);
    ++stages_published_;
  }

  void publish_path_and_map(const Estimator& estimator) {
    nav_msgs::Path path;
    path.header.frame_id = o_.map_frame;
    for (const auto& p : estimator.trajectory()) path.poses.push_back(stamped(p));
    if (!path.poses.empty()) path.header.stamp = path.poses.back().header.stamp;
    path_pub_.publish(path);
    ++paths_;
    visualization_msgs::MarkerArray markers;
    int id = 0;
    for (const auto& l : estimator.landmarks()) {
      visualization_msgs::Marker m;
      m.header = path.header;
      m.ns = "wisp_aps";
      m.id = id++;
      m.type = visualization_msgs::Marker::SPHERE;
      m.action = visualization_msgs::Marker::ADD;
      m.pose.position.x = l.position.x();
      m.pose.position.y = l.position.y();
      m.pose.position.z = l.position.z();
      m.pose.orientation.w = 1;
      m.scale.x = m.scale.y = m.scale.z = 0.3;
      m.color.r = 0.1f, m.color.g = 0.5f, m.color.b = 1.0f, m.color.a = 1.0f;
      markers.markers.push_back(m);
      m.ns = "wisp_ap_labels";
      m.type = visualization_msgs::Marker::TEXT_VIEW_FACING;
      m.text = l.id;
      m.pose.position.z += 0.4;
      markers.markers.push_back(m);
    }
    map_pub_.publish(markers);
  }

  const RosPublisherOptions o_;
  std::unique_ptr<ros::NodeHandle> nh_;
  ros::Publisher pose_pub_, path_pub_, map_pub_, tf_pub_, stages_pub_;
  std_msgs::String stages_msg_;
  size_t stages_published_ = 0;
  std::unique_ptr<MasterWatchdog> watchdog_;  // a ros_bridge in the same run has one too: harmless
  size_t reregistrations_ = 0;
  size_t samples_ = 0, poses_ = 0, paths_ = 0;
  FramePoses frames_;
  geometry_msgs::PoseStamped pose_msg_;
  tf2_msgs::TFMessage tf_msg_;
  double last_t_ = -1e300;
};

}  // namespace wisp::ros1

WISP_PLUGIN(wisp::ros1::RosPublisher, wisp::PluginKind::kSensor, "ros_publisher", "0.1.0",
            "Publishes the estimate on ROS: PoseStamped, Path, MarkerArray of APs, tf")
