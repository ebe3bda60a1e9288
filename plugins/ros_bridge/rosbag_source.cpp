// rosbag: plays a ROS 1 bag straight into a run, without a master. Colour and depth images
// (raw sensor_msgs/Image or sensor_msgs/CompressedImage, compressedDepth rvl/png included) are
// paired by timestamp into RgbdFrames; PoseStamped (and the other pose types evo reads) become
// pose streams; WiFi scans come as std_msgs/String JSON. Compressed images stay encoded: the
// run's codecs decode them. The whole bag is read when the source is created, so a malformed
// or truncated bag fails before any work, as a DataError naming the file.
#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <nav_msgs/Odometry.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <chrono>
#include <map>
#include <thread>

#include "bag_io.hpp"
#include "ros_bridge_options.hpp"
#include "ros_messages.hpp"
#include "wisp/error.hpp"
#include "wisp/live_stages.hpp"
#include "wisp/source.hpp"

namespace wisp::ros1 {

class RosbagSource : public PrecomputedSource {
 public:
  static Schema schema() { return rosbag_source_schema(); }

  explicit RosbagSource(const Config& c) : RosbagSource(c, read_rosbag_source_options(c)) {}

  RosbagSource(const Config& c, const RosbagSourceOptions& o)
      : file_(o.path),
        header_time_(o.time == "header"),
        rgbd_stream_(o.rgbd_stream),
        wifi_stream_(o.wifi_stream),
        pairer_(o.rgbd_max_dt_s),
        speed_(o.speed),
        depth_unit_m_(o.depth_unit_m),
        color_format_(o.color_format == "rgb" ? PixelFormat::kRgb8 : PixelFormat::kBgr8) {
    const std::string& color_topic = o.color_topic;
    const std::string& depth_topic = o.depth_topic;
    const std::string& wifi_topic = o.wifi_topic;
    intr_ = o.camera.intrinsics();
    if (color_topic.empty() && !depth_topic.empty())
      c.fail("rgbd.color_topic", "expected a colour topic for the depth topic " + depth_topic +
                                     " (an RgbdFrame needs colour)");
    std::vector<std::string> topics = pose_topics(c);
    for (const auto& t : {color_topic, depth_topic, wifi_topic})
      if (!t.empty()) topics.push_back(t);
    if (topics.empty())
      c.fail("poses", "expected at least one topic to read (rgbd.color_topic, poses, wifi.topic)");
    color_n_ = normalise_topic(color_topic);
    depth_n_ = normalise_topic(depth_topic);
    wifi_n_ = normalise_topic(wifi_topic);

    rosbag::Bag bag;
    open_bag(bag, file_);
    check_topics(bag, topics);
    std::map<std::string, size_t> count;
    for_each_message(bag, file_, topics, [&](const rosbag::MessageInstance& m) {
      const std::string topic = normalise_topic(m.getTopic());
      const std::string where =
          "topic " + m.getTopic() + " message " + std::to_string(count[topic]++);
      if (!color_n_.empty() && (topic == color_n_ || topic == depth_n_))
        add_image(m, where, topic == depth_n_);
      else if (topic == wifi_n_)
        add_wifi(m, where);
      else if (const auto it = pose_stream_of_.find(topic); it != pose_stream_of_.end())
        add_pose(m, where, it->second);
    });
    while (auto p = pairer_.pop(true)) add_frame(std::move(*p));
    pairer_.flush();
    // Header stamps need not follow record order; a source yields in time order.
    std::stable_sort(samples_.begin(), samples_.end(),
                     [](const Sample& a, const Sample& b) { return a.t < b.t; });
    has_rgbd_ = !color_n_.empty();
    has_wifi_ = !wifi_n_.empty();
  }

  std::vector<StreamInfo> streams() const override {
    std::vector<StreamInfo> s;
    if (has_rgbd_) s.push_back({rgbd_stream_, payload_index_of<RgbdFrame>(), 0});
    if (has_wifi_) s.push_back({wifi_stream_, payload_index_of<WifiScan>(), 0});
    for (const auto& p : pose_streams_) s.push_back({p, payload_index_of<GroundTruthSample>(), 0});
    return s;
  }

  // At `speed`, a sample waits until it is due. A frame's stages start when it was due (its
  // capture, in a replay) and it reaches the run when handed out: late when the run is behind.
  std::optional<Sample> next() override {
    std::optional<Sample> s = PrecomputedSource::next();
    if (!s || speed_ <= 0) return s;
    const auto now = std::chrono::steady_clock::now();
    if (!played_) {
      played_ = true;
      play_start_ = now;
      first_t_ = s->t;
    }
    const auto due = play_start_ + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                       std::chrono::duration<double>((s->t - first_t_) / speed_));
    if (due > now) std::this_thread::sleep_until(due);
    if (s->as<RgbdFrame>() && live_stages::enabled()) {
      const double handed = live_stages::wall_now();
      const double due_wall =
          handed - std::max(0.0, std::chrono::duration<double>(std::chrono::steady_clock::now() - due).count());
      for (const auto stage : {live_stages::kReceived, live_stages::kPaired, live_stages::kReleased})
        live_stages::mark(s->t, stage, due_wall);
      live_stages::mark(s->t, live_stages::kHanded, handed);
    }
    return s;
  }

  Metrics metrics() const override {
    return {{"frames", static_cast<double>(frames_)},
            {"unpaired_images", static_cast<double>(pairer_.dropped())},
            {"poses", static_cast<double>(poses_)},
            {"wifi_scans", static_cast<double>(wifi_scans_)}};
  }

 private:
  // The `poses` map's topics; each one's stream is kept by its normalised topic.
  std::vector<std::string> pose_topics(const Config& c) {
    std::vector<std::string> topics;
    const Config poses = c.child("poses");
    if (const ConfigNode* node = poses.node())
      for (const auto& [stream, topic] : node->entries) {
        if (!topic.is_scalar() || topic.scalar.empty())
          c.fail("poses." + stream, "expected a topic name");
        pose_stream_of_[normalise_topic(topic.scalar)] = stream;
        pose_streams_.push_back(stream);
        topics.push_back(topic.scalar);
      }
    return topics;
  }

  // Every topic asked for is in the bag, else a DataError listing those it has.
  void check_topics(rosbag::Bag& bag, const std::vector<std::string>& topics) const {
    std::vector<BagTopic> present;
    try {
      present = bag_topics(bag);
    } catch (const std::exception& e) {
      throw DataError(file_ + ": unreadable bag index (" + e.what() + ")");
    }
    for (const auto& t : topics) {
      const bool there = std::any_of(present.begin(), present.end(), [&](const BagTopic& b) {
        return normalise_topic(b.topic) == normalise_topic(t);
      });
      if (there) continue;
      std::string list;
      for (const auto& b : present) list += (list.empty() ? "" : ", ") + b.topic;
      throw DataError(file_ + ": no topic '" + t + "'; the bag has: " + (list.empty() ? "none" : list));
    }
  }

  // A colour or depth image, paired with its other half when there is a depth topic.
  void add_image(const rosbag::MessageInstance& m, const std::string& where, bool depth) {
    double t = to_seconds(m.getTime());
    Image img;
    if (auto raw = m.instantiate<sensor_msgs::Image>()) {
      if (header_time_) t = to_seconds(raw->header.stamp);
      img = from_image_msg(*raw, depth_unit_m_, where);
    } else if (auto z = m.instantiate<sensor_msgs::CompressedImage>()) {
      if (header_time_) t = to_seconds(z->header.stamp);
      img = from_compressed_msg(*z, color_format_, depth_unit_m_, where);
    } else {
      throw DataError(where + ": expected sensor_msgs/Image or CompressedImage, found " +
                      m.getDataType());
    }
    if (depth != (img.format == PixelFormat::kDepth16))
      throw DataError(where + ": expected a " + (depth ? "depth" : "colour") +
                      " image on this topic, found a " + (depth ? "colour" : "depth") + " one");
    if (depth_n_.empty()) {
      add_frame({t, std::move(img), Image{}});
      return;
    }
    (depth ? pairer_.add_depth(t, std::move(img)) : pairer_.add_color(t, std::move(img)));
    while (auto p = pairer_.pop()) add_frame(std::move(*p));
  }

  void add_wifi(const rosbag::MessageInstance& m, const std::string& where) {
    auto s = m.instantiate<std_msgs::String>();
    if (!s) throw DataError(where + ": expected std_msgs/String (WiFi JSON), found " + m.getDataType());
    double t = to_seconds(m.getTime());
    WifiScan scan = wifi_from_json(s->data, where, header_time_ ? &t : nullptr);
    samples_.push_back({t, wifi_stream_, std::move(scan)});
    ++wifi_scans_;
  }

  void add_pose(const rosbag::MessageInstance& m, const std::string& where,
                const std::string& stream) {
    double t = to_seconds(m.getTime());
    Pose3 pose;
    if (auto ps = m.instantiate<geometry_msgs::PoseStamped>()) {
      if (header_time_) t = to_seconds(ps->header.stamp);
      pose = from_pose_msg(ps->pose, where);
    } else if (auto pc = m.instantiate<geometry_msgs::PoseWithCovarianceStamped>()) {
      if (header_time_) t = to_seconds(pc->header.stamp);
      pose = from_pose_msg(pc->pose.pose, where);
    } else if (auto od = m.instantiate<nav_msgs::Odometry>()) {
      if (header_time_) t = to_seconds(od->header.stamp);
      pose = from_pose_msg(od->pose.pose, where);
    } else {
      throw DataError(where + ": expected geometry_msgs/PoseStamped, PoseWithCovarianceStamped "
                              "or nav_msgs/Odometry, found " + m.getDataType());
    }
    samples_.push_back({t, stream, GroundTruthSample{pose}});
    ++poses_;
  }

  void add_frame(RgbdPairer::Pair p) {
    const double t = p.t;
    samples_.push_back({t, rgbd_stream_, std::move(p).frame(intr_)});
    ++frames_;
  }

  std::string file_;
  bool header_time_;
  std::string rgbd_stream_, wifi_stream_;
  std::vector<std::string> pose_streams_;
  CameraIntrinsics intr_;
  RgbdPairer pairer_;
  bool has_rgbd_ = false, has_wifi_ = false;
  size_t frames_ = 0, poses_ = 0, wifi_scans_ = 0;
  double speed_;
  double depth_unit_m_;
  PixelFormat color_format_;
  std::string color_n_, depth_n_, wifi_n_;  ///< the normalised topics read (empty: none)
  std::map<std::string, std::string> pose_stream_of_;  ///< normalised topic -> stream
  bool played_ = false;
  std::chrono::steady_clock::time_point play_start_;
  double first_t_ = 0;
};

}  // namespace wisp::ros1

WISP_PLUGIN(wisp::ros1::RosbagSource, wisp::PluginKind::kSource, "rosbag", "0.1.0",
            "Plays a ROS 1 bag (images, compressedDepth, poses, WiFi JSON) without a master")
