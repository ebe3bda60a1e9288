#include "stream_command.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <std_msgs/String.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <iomanip>
#include <map>
#include <ostream>
#include <thread>

#include "commands.hpp"
#include "loader.hpp"
#include "ros_messages.hpp"
#include "master_watchdog.hpp"
#include "pair_encoder.hpp"
#include "ros_node.hpp"
#include "runtime.hpp"
#include "wisp/codec.hpp"
#include "wisp/error.hpp"
#include "wisp/source.hpp"

namespace wisp::ros1 {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

constexpr const char* kUsage =
    "usage: wisp stream CONFIG [options]\n"
    "  plays sources[N] of CONFIG (default: the first) at its real rate and publishes on ROS:\n"
    "    PREFIX/color   colour: sensor_msgs/CompressedImage (jpeg, png) or Image (raw)\n"
    "    PREFIX/depth   depth: CompressedImage \"16UC1; compressedDepth rvl|png\" or Image (raw)\n"
    "    PREFIX/<s>     geometry_msgs/PoseStamped of each pose stream s (e.g. groundtruth)\n"
    "    PREFIX/wifi    std_msgs/String WiFi scan JSON (see plugins/ros_bridge/README.md)\n"
    "    PREFIX/end     std_msgs/String, latched: the number of frames sent, at the end\n"
    "  The master is $ROS_MASTER_URI. The server side is `wisp run` with a ros_bridge source.\n"
    "\n"
    "  --color jpeg|png|raw   colour encoding (default jpeg)\n"
    "  --quality Q            JPEG quality 1..100 (default 90)\n"
    "  --depth rvl|png|raw    depth encoding (default rvl)\n"
    "  --png-level N          PNG zlib level 0..9 for png colour/depth (default 1)\n"
    "  --frames N             stop after N RGB-D frames (default: all)\n"
    "  --speed X              play X times the real rate; 0: as fast as possible (default 1)\n"
    "  --prefix P             topic prefix (default /wisp)\n"
    "  --wait-subscribers S   wait up to S seconds for a subscriber to colour and depth\n"
    "                         before the first frame (default 30; 0: do not wait)\n"
    "  --node-name NAME       ROS node name (default wisp_robot)\n"
    "  --subscribers N        subscribers to wait for on each topic (default 1)\n"
    "  --bag FILE             also record every message published to this ROS bag\n"
    "  --offline              no master, no publishing: only write --bag (default --speed 0)\n"
    "  --source N             which source of CONFIG\n"
    "  --set key=value        override a config key (repeatable)\n"
    "\n"
    "Exit codes: 0 ok, 2 usage or config error, 3 data error or no master, 4 plugin error.\n";

struct StreamArgs {
  std::string config;
  std::vector<std::string> overrides;
  std::string color = "jpeg", depth = "rvl", prefix = "/wisp", node = "wisp_robot";
  int quality = 90, png_level = 1;
  long frames = -1;
  double speed = 1, wait_s = 30;
  long source = 0;
  long subscribers = 1;
  std::string bag;
  bool offline = false, speed_given = false;
};

double number(const std::string& flag, const std::string& v, double lo, double hi) {
  char* end = nullptr;
  const double x = std::strtod(v.c_str(), &end);
  if (v.empty() || *end || !(x >= lo && x <= hi))
    throw ConfigError("wisp stream: " + flag + " expects a number in [" + std::to_string(lo) +
                      ", " + std::to_string(hi) + "], found '" + v + "'");
  return x;
}

StreamArgs parse(const std::vector<std::string>& args, bool& help) {
  StreamArgs a;
  for (size_t i = 0; i < args.size(); ++i) {
    std::string v;
    auto take = [&](const char* flag) { return take_flag_value(args, i, flag, v, "stream"); };
    if (args[i] == "-h" || args[i] == "--help") {
      help = true;
      return a;
    } else if (take("--set")) {
      a.overrides.push_back(v);
    } else if (take("--color")) {
      if (v != "jpeg" && v != "png" && v != "raw")
        throw ConfigError("wisp stream: --color expects jpeg, png or raw, found '" + v + "'");
      a.color = v;
    } else if (take("--depth")) {
      if (v != "rvl" && v != "png" && v != "raw")
        throw ConfigError("wisp stream: --depth expects rvl, png or raw, found '" + v + "'");
      a.depth = v;
    } else if (take("--quality")) {
      a.quality = static_cast<int>(number("--quality", v, 1, 100));
    } else if (take("--png-level")) {
      a.png_level = static_cast<int>(number("--png-level", v, 0, 9));
    } else if (take("--frames")) {
      a.frames = static_cast<long>(number("--frames", v, 0, 1e9));
    } else if (take("--speed")) {
      a.speed = number("--speed", v, 0, 1e6);
      a.speed_given = true;
    } else if (take("--wait-subscribers")) {
      a.wait_s = number("--wait-subscribers", v, 0, 1e6);
    } else if (take("--prefix")) {
      a.prefix = v;
    } else if (take("--subscribers")) {
      a.subscribers = static_cast<long>(number("--subscribers", v, 1, 1000));
    } else if (args[i] == "--offline") {
      a.offline = true;
    } else if (take("--bag")) {
      a.bag = v;
    } else if (take("--node-name")) {
      a.node = v;
    } else if (take("--source")) {
      a.source = static_cast<long>(number("--source", v, 0, 1e6));
    } else if (!args[i].empty() && args[i][0] == '-') {
      throw ConfigError("wisp stream: unknown option '" + args[i] + "'\n" + kUsage);
    } else if (a.config.empty()) {
      a.config = args[i];
    } else {
      throw ConfigError("wisp stream: one CONFIG expected, found a second: '" + args[i] + "'");
    }
  }
  if (a.config.empty()) throw ConfigError(std::string("wisp stream: expected CONFIG\n") + kUsage);
  if (a.offline && a.bag.empty())
    throw ConfigError("wisp stream: --offline publishes nothing, so it needs --bag FILE");
  if (a.offline && !a.speed_given) a.speed = 0;
  return a;
}


// A codec plugin made from a few YAML keys, validated against its schema.
PluginHandle<Codec> make_codec(PluginLoader& loader, const std::string& name,
                               const std::string& yaml) {
  auto root = std::make_shared<ConfigNode>(parse_config_string(yaml, "wisp stream"));
  const FoundPlugin& plugin = loader.find(name, PluginKind::kCodec);
  plugin.descriptor->schema().validate(*root, "wisp stream codec (" + name + ")");
  return loader.create<Codec>(plugin, Config(root, root.get(), name, 0));
}

// Advertises through a node, or (offline: no node) hands out invalid publishers.
struct Advertiser {
  ros::NodeHandle* nh;
  template <typename M>
  ros::Publisher advertise(const std::string& topic, uint32_t q, bool latch = false) {
    return nh ? nh->advertise<M>(topic, q, latch) : ros::Publisher();
  }
};

struct StreamStats {
  size_t messages = 0, bytes = 0;
  std::vector<double> encode_ms;
};

double median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}
double mean(const std::vector<double>& v) {
  double s = 0;
  for (double x : v) s += x;
  return v.empty() ? 0 : s / v.size();
}

// The source the run file's sources[a.source] names, validated against its plugin's schema
// and seeded as a run seeds it; `instance` is its name.
PluginHandle<Source> make_stream_source(const StreamArgs& a, const std::shared_ptr<ConfigNode>& root,
                                        PluginLoader& loader, std::string& instance) {
  ConfigNode* sources = root->find("sources");
  if (!sources || static_cast<size_t>(a.source) >= sources->items.size())
    throw ConfigError(a.config + ": sources: no sources[" + std::to_string(a.source) + "]");
  ConfigNode& section = sources->items[a.source];
  const ConfigNode* type_node = section.find("type");
  if (!type_node || !type_node->is_scalar())
    throw ConfigError(a.config + ": sources[" + std::to_string(a.source) + "]: no `type:`");
  const std::string type = type_node->scalar;
  const FoundPlugin& plugin = loader.find(type, PluginKind::kSource);
  const std::string path = "sources[" + std::to_string(a.source) + "]";
  plugin.descriptor->schema().validate(section, path + " (" + type + ")", {"type", "name", "inputs"});
  const ConfigNode* name = section.find("name");
  instance = name && name->is_scalar() && !name->scalar.empty() ? name->scalar : type;
  const Config run(root, root.get(), "", 0);
  const uint64_t seed = derive_seed(static_cast<uint64_t>(read_run_settings(run).seed), instance);
  return loader.create<Source>(plugin, Config(root, &section, path, seed));
}

// Waits up to a.wait_s for a.subscribers on every publisher in `waited`; says which fell short.
void wait_for_subscribers(const std::vector<ros::Publisher*>& waited, const StreamArgs& a,
                          std::ostream& err) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(a.wait_s);
  auto short_of = [&]() -> ros::Publisher* {
    for (ros::Publisher* p : waited)
      if (p->getNumSubscribers() < static_cast<uint32_t>(a.subscribers)) return p;
    return nullptr;
  };
  while (short_of() && Clock::now() < deadline)
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  if (ros::Publisher* p = short_of())
    err << "wisp stream: " << p->getNumSubscribers() << " subscriber(s) to " << p->getTopic()
        << " after " << a.wait_s << " s, expected " << a.subscribers << "; streaming anyway\n";
}

// The summary table: frames per second, and per stream its messages, bit rate and encode time.
void print_stream_stats(std::ostream& out, const std::string& instance, size_t frames,
                        double seconds, const std::map<std::string, StreamStats>& stats,
                        const MasterWatchdog* watchdog) {
  out << "streamed " << frames << " frames from '" << instance << "' in " << std::fixed
      << std::setprecision(2) << seconds << " s: " << (seconds > 0 ? frames / seconds : 0)
      << " frames/s\n";
  out << "  stream          messages    Mbit/s  encode ms (mean / median)\n";
  double total = 0;
  for (const auto& [label, st] : stats) {
    const double mbit = seconds > 0 ? st.bytes * 8.0 / seconds / 1e6 : 0;
    total += mbit;
    out << "  " << std::left << std::setw(14) << label << std::right << std::setw(10)
        << st.messages << std::setw(10) << std::setprecision(2) << mbit;
    if (!st.encode_ms.empty())
      out << "  " << std::setprecision(3) << mean(st.encode_ms) << " / " << median(st.encode_ms);
    out << "\n";
  }
  out << "  total                     " << std::setw(10) << std::setprecision(2) << total << "\n";
  if (watchdog && watchdog->reregistrations() > 0)
    out << "  topics registered again with a restarted master " << watchdog->reregistrations()
        << " time(s)\n";
}

}  // namespace

// Long: the publishers, the bag and the send loop share the node's and the codecs' lifetimes,
// and the loop's three sample kinds each publish and record through one `send`.
int stream_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  bool help = false;
  const StreamArgs a = parse(args, help);
  if (help) {
    out << kUsage;
    return kExitOk;
  }
  std::shared_ptr<ConfigNode> root = load_run_config(a.config, a.overrides);
  PluginLoader loader(plugin_paths(*root));
  std::string instance;
  PluginHandle<Source> source = make_stream_source(a, root, loader, instance);

  PluginHandle<Codec> color_codec, depth_codec;
  const std::string level = std::to_string(a.png_level);
  if (a.color == "jpeg")
    color_codec = make_codec(loader, "codec_png", "format: jpeg\nquality: " + std::to_string(a.quality));
  else if (a.color == "png")
    color_codec = make_codec(loader, "codec_png", "format: png\nlevel: " + level);
  if (a.depth == "rvl")
    depth_codec = make_codec(loader, "codec_rvl", "framing: ros");
  else if (a.depth == "png")
    depth_codec = make_codec(loader, "codec_png", "format: png\nlevel: " + level);

  // Offline: no node; the publishers stay invalid and only the bag is written.
  if (!a.offline) ensure_node(a.node, 10);
  std::unique_ptr<ros::NodeHandle> node = a.offline ? nullptr : std::make_unique<ros::NodeHandle>();
  // Declared after the node: stops before it. Registers the topics again with a restarted master.
  std::unique_ptr<MasterWatchdog> watchdog = a.offline ? nullptr : std::make_unique<MasterWatchdog>();
  Advertiser nh{node.get()};
  const uint32_t q = 2000;  // deep queues: loopback keeps up, a slow link drops the oldest
  ros::Publisher color_pub = color_codec ? nh.advertise<sensor_msgs::CompressedImage>(a.prefix + "/color", q)
                                         : nh.advertise<sensor_msgs::Image>(a.prefix + "/color", q);
  ros::Publisher depth_pub = depth_codec ? nh.advertise<sensor_msgs::CompressedImage>(a.prefix + "/depth", q)
                                         : nh.advertise<sensor_msgs::Image>(a.prefix + "/depth", q);
  ros::Publisher wifi_pub;  // only when the source has WiFi: ros_bridge waits for every publisher
  ros::Publisher end_pub = nh.advertise<std_msgs::String>(a.prefix + "/end", 1, true);
  std::map<std::string, ros::Publisher> pose_pubs;
  bool has_rgbd = false, has_wifi = false;
  for (const auto& info : source->streams()) {
    if (info.payload_index == payload_index_of<GroundTruthSample>())
      pose_pubs.emplace(info.name,
                        nh.advertise<geometry_msgs::PoseStamped>(a.prefix + "/" + info.name, q));
    has_rgbd |= info.payload_index == payload_index_of<RgbdFrame>();
    has_wifi |= info.payload_index == payload_index_of<WifiScan>();
  }
  if (has_wifi) wifi_pub = nh.advertise<std_msgs::String>(a.prefix + "/wifi", q);
  std::vector<ros::Publisher*> waited;
  if (has_rgbd) waited = {&color_pub, &depth_pub};
  if (has_wifi) waited.push_back(&wifi_pub);
  for (auto& [stream, pub] : pose_pubs) waited.push_back(&pub);
  if (a.wait_s > 0 && !a.offline) wait_for_subscribers(waited, a, err);
  std::unique_ptr<rosbag::Bag> bag;
  if (!a.bag.empty()) {
    bag = std::make_unique<rosbag::Bag>();
    try {
      bag->open(a.bag, rosbag::bagmode::Write);
    } catch (const std::exception& e) {
      throw DataError(a.bag + ": cannot write the bag (" + std::string(e.what()) + ")");
    }
  }
  // Publishes (online) and records (with --bag) one message.
  auto send = [&](ros::Publisher& pub, const std::string& topic, const auto& msg, double t) {
    if (pub) pub.publish(msg);
    // A bag's record time must be >= ros::TIME_MIN (a simulator starts at t = 0).
    if (bag) bag->write(topic, std::max(to_ros_time(t), ros::TIME_MIN), msg);
  };

  std::map<std::string, StreamStats> stats;
  PairEncoder encoder;
  size_t frames = 0;
  bool have_t0 = false;
  double t0 = 0;
  const auto wall0 = Clock::now();
  source->start();
  try {
    while (auto s = source->next()) {
      if (a.frames >= 0 && frames >= static_cast<size_t>(a.frames)) break;
      if (!have_t0) t0 = s->t, have_t0 = true;
      if (a.speed > 0)
        std::this_thread::sleep_until(wall0 + std::chrono::duration_cast<Clock::duration>(
                                                  std::chrono::duration<double>((s->t - t0) / a.speed)));
      if (const auto* f = s->as<RgbdFrame>()) {
        // Colour and depth are encoded at once (the frame costs the slower encode).
        const auto e = encoder.encode(color_codec.get(), f->color, depth_codec.get(), f->depth);
        auto send_image = [&](const Image& raw, const Image& enc, double encode_ms, bool coded,
                              ros::Publisher& pub, const std::string& topic,
                              const std::string& label) {
          if (raw.empty()) return;
          StreamStats& st = stats[label];
          st.encode_ms.push_back(coded ? encode_ms : 0);
          if (coded) {
            const auto msg = to_compressed_msg(enc, s->t, "camera");
            st.bytes += msg.data.size();
            send(pub, topic, msg, s->t);
          } else {
            const auto msg = to_image_msg(raw, s->t, "camera");
            st.bytes += msg.data.size();
            send(pub, topic, msg, s->t);
          }
          ++st.messages;
        };
        send_image(f->color, e.color, e.color_ms, static_cast<bool>(color_codec), color_pub,
                   a.prefix + "/color", "color " + a.color);
        send_image(f->depth, e.depth, e.depth_ms, static_cast<bool>(depth_codec), depth_pub,
                   a.prefix + "/depth", "depth " + a.depth);
        ++frames;
      } else if (const auto* gt = s->as<GroundTruthSample>()) {
        auto it = pose_pubs.find(s->stream);
        if (it == pose_pubs.end())
          it = pose_pubs.emplace(s->stream, nh.advertise<geometry_msgs::PoseStamped>(a.prefix + "/" + s->stream, q)).first;
        geometry_msgs::PoseStamped m;
        m.header.stamp = to_ros_time(s->t);
        m.header.frame_id = "map";
        m.pose = to_pose_msg(gt->pose);
        send(it->second, a.prefix + "/" + s->stream, m, s->t);
        ++stats["poses"].messages;
      } else if (const auto* w = s->as<WifiScan>()) {
        std_msgs::String m;
        m.data = wifi_to_json(*w, s->t);
        stats["wifi"].bytes += m.data.size();
        ++stats["wifi"].messages;
        if (!wifi_pub) wifi_pub = nh.advertise<std_msgs::String>(a.prefix + "/wifi", q);
        send(wifi_pub, a.prefix + "/wifi", m, s->t);
      }
    }
  } catch (...) {
    source->stop();
    throw;
  }
  source->stop();
  const double seconds = std::chrono::duration<double>(Clock::now() - wall0).count();
  std_msgs::String end;
  end.data = std::to_string(frames);
  if (end_pub) end_pub.publish(end);
  if (bag) bag->close();
  // roscpp sends asynchronously: give the queues time to drain before the node goes away.
  if (!a.offline) std::this_thread::sleep_for(std::chrono::milliseconds(1500));

  print_stream_stats(out, instance, frames, seconds, stats, watchdog.get());
  return kExitOk;
}

}  // namespace wisp::ros1
