// ros_bridge: the server side of remote RGB-D SLAM. Subscribes to a robot's colour and depth
// topics (raw sensor_msgs/Image, or CompressedImage: JPEG/PNG colour, compressedDepth RVL/PNG
// depth), pose topics and WiFi scans (std_msgs/String JSON), pairs colour and depth by
// timestamp and yields the samples in time order. Compressed images stay encoded for the run's
// codecs. A message that cannot be read (bad framing, wrong encoding, malformed JSON) is
// counted as lost and the run goes on; so is a frame the codec cannot decode (the runtime
// drops it, since this source is live()).
//
// The run ends when the robot's end marker arrives (std_msgs/String on end_topic, holding the
// number of frames sent), after idle_timeout_s without messages, or after max_frames frames.
#include <geometry_msgs/PoseStamped.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <chrono>
#include <deque>
#include <map>
#include <memory>
#include <optional>

#include "bag_io.hpp"
#include "ros_bridge_options.hpp"
#include "ros_messages.hpp"
#include "master_watchdog.hpp"
#include "release_order.hpp"
#include "ros_node.hpp"
#include "wisp/error.hpp"
#include "wisp/live_stages.hpp"
#include "wisp/source.hpp"

namespace wisp::ros1 {

class RosBridgeSource : public Source {
 public:
  static Schema schema() { return ros_bridge_source_schema(); }

  explicit RosBridgeSource(const Config& c)
      : RosBridgeSource(c, read_ros_bridge_source_options(c)) {}

  RosBridgeSource(const Config& c, const RosBridgeSourceOptions& o)
      : o_(o),
        color_raw_(o.color_transport == "raw"),
        depth_raw_(o.depth_transport == "raw"),
        color_format_(o.color_format == "rgb" ? PixelFormat::kRgb8 : PixelFormat::kBgr8),
        pairer_(o.rgbd_max_dt_s) {
    intr_ = o.camera.intrinsics();
    color_where_ = "topic " + o_.color_topic;  // made once: no string a message
    depth_where_ = "topic " + o_.depth_topic;
    if (o_.color_topic.empty() && !o_.depth_topic.empty())
      c.fail("rgbd.color_topic", "expected a colour topic for the depth topic " + o_.depth_topic);
    if (const ConfigNode* node = c.child("poses").node())
      for (const auto& [stream, topic] : node->entries) {
        if (!topic.is_scalar() || topic.scalar.empty())
          c.fail("poses." + stream, "expected a topic name");
        pose_topics_.emplace_back(stream, topic.scalar);
      }
    // The inputs the release order waits for: colour (the frames' times), each pose topic,
    // WiFi. Depth is not one: a colour image waiting for its depth holds the order itself.
    size_t inputs = 0;
    if (!o_.color_topic.empty()) color_in_ = inputs++;
    for (size_t i = 0; i < pose_topics_.size(); ++i) pose_in_.push_back(inputs++);
    if (!o_.wifi_topic.empty()) wifi_in_ = inputs++;
    order_ = ReleaseOrder(inputs, o_.reorder_s);
    if (!o_.wifi_topic.empty()) order_.paces(wifi_in_, false);
    input_subs_.assign(inputs, std::nullopt);
  }

  std::vector<StreamInfo> streams() const override {
    std::vector<StreamInfo> s;
    if (!o_.color_topic.empty()) s.push_back({o_.rgbd_stream, payload_index_of<RgbdFrame>(), 0});
    if (!o_.wifi_topic.empty()) s.push_back({o_.wifi_stream, payload_index_of<WifiScan>(), 0});
    for (const auto& [stream, topic] : pose_topics_)
      s.push_back({stream, payload_index_of<GroundTruthSample>(), 0});
    return s;
  }

  // A live stream: a frame whose payload its codec cannot decode is dropped, not fatal.
  bool live() const override { return true; }

  void start() override {
    ensure_node(o_.node_name, o_.master_timeout_s);
    nh_ = std::make_unique<ros::NodeHandle>();
    nh_->setCallbackQueue(&queue_);
    const ros::TransportHints hints = ros::TransportHints().tcpNoDelay();
    if (!o_.color_topic.empty()) {
      input_subs_[color_in_] = subs_.size();
      if (color_raw_)
        subs_.push_back(subscribe_image<sensor_msgs::Image>(
            o_.color_topic, hints, [this](const sensor_msgs::ImageConstPtr& m) {
              on_image(false, to_seconds(m->header.stamp), from_image_msg(*m, o_.depth_unit_m, color_where_));
            }));
      else
        subs_.push_back(subscribe_image<sensor_msgs::CompressedImage>(
            o_.color_topic, hints, [this](const sensor_msgs::CompressedImageConstPtr& m) {
              on_image(false, to_seconds(m->header.stamp),
                       from_compressed_msg(m, color_format_, o_.depth_unit_m, color_where_));
            }));
    }
    if (!o_.depth_topic.empty()) {
      if (depth_raw_)
        subs_.push_back(subscribe_image<sensor_msgs::Image>(
            o_.depth_topic, hints, [this](const sensor_msgs::ImageConstPtr& m) {
              on_image(true, to_seconds(m->header.stamp), from_image_msg(*m, o_.depth_unit_m, depth_where_));
            }));
      else
        subs_.push_back(subscribe_image<sensor_msgs::CompressedImage>(
            o_.depth_topic, hints, [this](const sensor_msgs::CompressedImageConstPtr& m) {
              on_image(true, to_seconds(m->header.stamp),
                       from_compressed_msg(m, color_format_, o_.depth_unit_m, depth_where_));
            }));
    }
    for (size_t i = 0; i < pose_topics_.size(); ++i) {
      const std::string s = pose_topics_[i].first, t = pose_topics_[i].second;
      const size_t in = pose_in_[i];
      input_subs_[in] = subs_.size();
      subs_.push_back(nh_->subscribe<geometry_msgs::PoseStamped>(
          t, static_cast<uint32_t>(o_.queue_size), [this, s, t, in](const geometry_msgs::PoseStampedConstPtr& m) {
            guarded(t, [&] {
              const double stamp = to_seconds(m->header.stamp);
              const Pose3 pose = from_pose_msg(m->pose, "topic " + t);
              order_.heard(in, stamp);
              hold({stamp, s, GroundTruthSample{pose}});
            });
          }, ros::VoidConstPtr(), hints));
    }
    if (!o_.wifi_topic.empty()) {
      input_subs_[wifi_in_] = subs_.size();
      subs_.push_back(nh_->subscribe<std_msgs::String>(
          o_.wifi_topic, static_cast<uint32_t>(o_.queue_size), [this](const std_msgs::StringConstPtr& m) {
            guarded(o_.wifi_topic, [&] {
              // String has no header: the scan's time is the "t" of the JSON when present.
              double t = ros::Time::now().toSec();
              const WifiScan scan = wifi_from_json(m->data, "topic " + o_.wifi_topic, &t);
              order_.heard(wifi_in_, t);
              hold({t, o_.wifi_stream, scan});
            });
          }, ros::VoidConstPtr(), hints));
    }
    if (!o_.end_topic.empty())
      subs_.push_back(nh_->subscribe<std_msgs::String>(
          o_.end_topic, 10, [this](const std_msgs::StringConstPtr& m) {
            touch();
            ended_ = true;
            try {
              frames_announced_ = std::stod(m->data);
            } catch (const std::exception&) {
              frames_announced_ = -1;
            }
          }, ros::VoidConstPtr(), hints));
    watchdog_ = std::make_unique<MasterWatchdog>();
    started_at_ = Clock::now();
  }

  void stop() override {
    if (watchdog_) reregistrations_ = watchdog_->reregistrations();
    watchdog_.reset();
    subs_.clear();
    nh_.reset();
  }

  std::optional<Sample> next() override {
    for (;;) {
      if (!ready_.empty()) {
        Sample s = std::move(ready_.front());
        ready_.pop_front();
        if (s.as<RgbdFrame>()) live_stages::mark(s.t, live_stages::kHanded, live_stages::wall_now());
        return s;
      }
      if (finished_) return std::nullopt;
      if (o_.max_frames > 0 && frames_in_ >= static_cast<size_t>(o_.max_frames)) {
        finish_input();
        continue;
      }
      queue_.callAvailable(ros::WallDuration(0.02));
      const auto now = Clock::now();
      const bool idle = any_message_ && o_.idle_timeout_s > 0 &&
                        seconds(now - last_message_) > o_.idle_timeout_s;
      const bool never = !any_message_ && seconds(now - started_at_) > o_.start_timeout_s;
      // After the end marker, keep draining until the frames it announced are in (or idle).
      const bool all_in = ended_ && (frames_announced_ < 0 ||
                                     frames_in_ + lost_ + pairer_.dropped() >=
                                         static_cast<size_t>(frames_announced_));
      if (all_in || idle || never || (ended_ && seconds(now - last_message_) > 1.0)) {
        finish_input();
        continue;
      }
      release(false);
    }
  }

  /// Message time between a sample's stamp and the newest input when it was released:
  /// the wait the ordering cost it.
  struct Lag {
    double sum = 0, max = 0;
    size_t n = 0;
  };

  Metrics metrics() const override {
    // Frames the robot announced that never became a sample: lost, unpaired, or not received
    // at all (a dropped connection, a full queue).
    const double missing =
        frames_announced_ >= 0 ? std::max(0.0, frames_announced_ - static_cast<double>(frames_))
                               : 0.0;
    return {{"frames", static_cast<double>(frames_)},
            {"frames_announced", frames_announced_},
            {"frames_missing", missing},
            {"master_reregistrations",
             static_cast<double>(watchdog_ ? watchdog_->reregistrations() : reregistrations_)},
            {"lost_messages", static_cast<double>(lost_)},
            {"unpaired_images", static_cast<double>(pairer_.dropped())},
            {"late_samples", static_cast<double>(late_)},
            {"late_wifi_passed", static_cast<double>(late_wifi_)},
            {"release_wait_s_mean", lag_.n ? lag_.sum / lag_.n : 0.0},
            {"release_wait_s_max", lag_.max},
            {"poses", static_cast<double>(poses_)},
            {"wifi_scans", static_cast<double>(wifi_scans_)}};
  }

 private:
  using Clock = std::chrono::steady_clock;
  static double seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

  void touch() {
    any_message_ = true;
    last_message_ = Clock::now();
  }

  // An image subscription whose callback gets the message event: it carries when roscpp read
  // the message off the socket, the end of the link in a live run's latency breakdown.
  template <typename M, typename F>
  ros::Subscriber subscribe_image(const std::string& topic, const ros::TransportHints& hints,
                                  F convert) {
    using Event = ros::MessageEvent<M const>;
    ros::SubscribeOptions ops;
    ops.initByFullCallbackType<const Event&>(topic, static_cast<uint32_t>(o_.queue_size), [this, topic, convert](const Event& ev) {
      const auto& m = ev.getConstMessage();
      live_stages::mark(to_seconds(m->header.stamp), live_stages::kReceived, ev.getReceiptTime().toSec());
      guarded(topic, [&] { convert(m); });
    });
    ops.transport_hints = hints;
    return nh_->subscribe(ops);
  }

  // Runs one callback's conversion; a message that cannot be read is lost, not fatal.
  template <typename F>
  void guarded(const std::string& topic, F&& f) {
    touch();
    try {
      f();
    } catch (const Error& e) {
      ++lost_;
      if (lost_ <= 5) ROS_WARN("wisp ros_bridge: lost a message on %s: %s", topic.c_str(), e.what());
    }
  }

  void on_image(bool depth, double t, Image img) {
    if (depth != (img.format == PixelFormat::kDepth16))
      throw DataError("expected a " + std::string(depth ? "depth" : "colour") + " image");
    if (!depth) order_.heard(color_in_, t);
    if (o_.depth_topic.empty()) {
      add_frame({t, std::move(img), Image{}});
      return;
    }
    (depth ? pairer_.add_depth(t, std::move(img)) : pairer_.add_color(t, std::move(img)));
    while (auto p = pairer_.pop()) add_frame(std::move(*p));
    order_.waiting(color_in_, pairer_.oldest_waiting());
  }

  void add_frame(RgbdPairer::Pair p) {
    const double t = p.t;
    RgbdFrame f = std::move(p).frame(intr_);
    ++frames_in_;
    live_stages::mark(t, live_stages::kPaired, live_stages::wall_now());
    hold({t, o_.rgbd_stream, std::move(f)});
  }

  // A late WiFi scan goes on at once (the runtime and the estimators take a live source's
  // measurement out of order); a late frame or pose is dropped (trackers need frames in order).
  void hold(Sample s) {
    const double t = s.t;
    if (t < held_.last_released()) {
      if (s.as<WifiScan>()) {
        ++late_wifi_;
        ++wifi_scans_;
        ready_.push_back(std::move(s));
      } else {
        ++late_;
      }
      return;
    }
    held_.hold(t, std::move(s));
  }

  // Moves the held samples the order allows (all of them at the end) to ready_. An input
  // nobody publishes on cannot send anything, so it is not waited for.
  void release(bool all) {
    auto out = [this](double t, Sample s) {
      const double lag = std::max(0.0, order_.newest() - t);
      lag_.sum += lag;
      lag_.max = std::max(lag_.max, lag);
      ++lag_.n;
      if (s.as<RgbdFrame>()) {
        ++frames_;
        live_stages::mark(t, live_stages::kReleased, live_stages::wall_now());
      }
      if (s.as<GroundTruthSample>()) ++poses_;
      if (s.as<WifiScan>()) ++wifi_scans_;
      ready_.push_back(std::move(s));
    };
    if (all) return held_.release_all(out);
    for (size_t i = 0; i < input_subs_.size(); ++i)
      order_.active(i, input_subs_[i] && subs_[*input_subs_[i]].getNumPublishers() > 0);
    held_.release(order_.watermark(), out);
  }

  void finish_input() {
    while (auto p = pairer_.pop(true)) add_frame(std::move(*p));
    pairer_.flush();
    release(true);
    finished_ = true;
  }

  const RosBridgeSourceOptions o_;
  std::string color_where_, depth_where_;
  bool color_raw_, depth_raw_;
  PixelFormat color_format_;
  std::vector<std::pair<std::string, std::string>> pose_topics_;
  CameraIntrinsics intr_;
  RgbdPairer pairer_;

  ros::CallbackQueue queue_;
  std::unique_ptr<ros::NodeHandle> nh_;
  std::vector<ros::Subscriber> subs_;
  std::unique_ptr<MasterWatchdog> watchdog_;
  size_t reregistrations_ = 0;

  size_t color_in_ = 0, wifi_in_ = 0;
  std::vector<size_t> pose_in_;
  std::vector<std::optional<size_t>> input_subs_;  // each input's subscriber in subs_
  ReleaseOrder order_{0, 0.5};
  HeldSamples<Sample> held_;
  Lag lag_;
  std::deque<Sample> ready_;
  bool any_message_ = false, ended_ = false, finished_ = false;
  double frames_announced_ = -1;
  Clock::time_point started_at_, last_message_;
  size_t frames_ = 0, frames_in_ = 0, poses_ = 0, wifi_scans_ = 0, lost_ = 0, late_ = 0;
  size_t late_wifi_ = 0;
};

}  // namespace wisp::ros1

WISP_PLUGIN(wisp::ros1::RosBridgeSource, wisp::PluginKind::kSource, "ros_bridge", "0.1.0",
            "Live ROS 1 topics (colour, compressedDepth RVL/PNG depth, poses, WiFi JSON)")
