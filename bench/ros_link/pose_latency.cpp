// bench_ros_pose_latency: remote SLAM end to end, capture -> pose. This process is the robot:
// it stamps each 640x480 RGB-D frame at capture (wall clock), encodes it and publishes it at
// 30 fps; a `wisp run` child (ros_bridge -> vision_orb -> ros_publisher) tracks it and
// publishes the frame's pose with that stamp; this process records when the pose came back.
// Per codec: capture -> pose median / p95 / p99 / max, frames sent and dropped (never reached
// the tracker), poses received, and where the time went, from the stamps the server publishes
// with each pose (ros_publisher's stages_topic):
//   link      capture -> the last of the frame's two messages read off the server's socket
//             (encode + publish + transport)
//   queue     -> the bridge's callback ran (the run thread was busy with earlier frames)
//   reorder   -> the time ordering released it
//   ready     -> handed to the run (behind samples released with it)
//   tracking  the tracker's features and pose
//   mapping   mapping in line before the pose was known (local BA, loop detection)
//   other     the rest of the run's step: decode, the estimator's update, other sensors
//   publish   estimate updated -> the pose received here
// The stages add up to capture -> pose. All stamps are this machine's wall clock.
// Frames: 7-Scenes from shared/data (consecutive, so the tracker can follow them), else (or
// with --sim) the simulator's corridor. Starts its own rosmaster on a free loopback port.
// --record-bags DIR also writes what each codec's run sent to DIR/<codec>.bag; --play-bags DIR
// then makes the same table offline: `wisp run` with the rosbag source at real rate (speed 1),
// a frame counted from when it was due (no link, no ordering).
// --json FILE writes {"<codec>": {"capture_to_pose_ms": {median, p95, p99, max},
// "frames_dropped", "frames_sent", "poses_received", "stages_ms": {<stage>: {...}}}}.
//
//   ./build-ros/bench/ros_link/bench_ros_pose_latency [--frames N] [--fps F]
//       [--codecs rvl+jpeg,png+jpeg,raw] [--sim] [--estimator sliding_window|batch]
//       [--ba inline|background] [--json FILE] [--keep DIR] [--record-bags DIR | --play-bags DIR]
#include <arpa/inet.h>
#include <geometry_msgs/PoseStamped.h>
#include <netinet/in.h>
#include <ros/ros.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <signal.h>
#include <std_msgs/String.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>

#include "link_bench_support.hpp"
#include "loader.hpp"
#include "outputs/atomic_file.hpp"
#include "outputs/json_text.hpp"
#include "pair_encoder.hpp"
#include "ros_messages.hpp"
#include "wisp/codec.hpp"
#include "wisp/live_stages.hpp"
#include "wisp/source.hpp"

namespace {

using namespace wisp;
using wisp::bench::free_port;
using wisp::bench::make_codec;
using wisp::bench::pct;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using nlohmann::json;

struct LinkCodec {
  std::string name;   // as in the table and the JSON
  std::string topic;  // topic-safe
  std::string depth;  // "raw", "rvl", "png"; colour is JPEG q90 unless depth is raw
};
const std::vector<LinkCodec> kCodecs = {
    {"rvl+jpeg", "rvl_jpeg", "rvl"}, {"png+jpeg", "png_jpeg", "png"}, {"raw", "raw", "raw"}};



json summary(const std::vector<double>& v) {
  return {{"median", pct(v, 0.5)}, {"p95", pct(v, 0.95)}, {"p99", pct(v, 0.99)},
          {"max", v.empty() ? 0.0 : *std::max_element(v.begin(), v.end())}};
}


pid_t spawn(const std::string& command) {
  const pid_t pid = ::fork();
  if (pid == 0) {
    ::setpgid(0, 0);
    ::execl("/bin/sh", "sh", "-c", command.c_str(), static_cast<char*>(nullptr));
    ::_exit(127);
  }
  return pid;
}

// Its exit code, or -1 after `timeout_s` (then it is killed, with its group).
int wait_for(pid_t pid, double timeout_s) {
  const auto deadline = Clock::now() + std::chrono::duration<double>(timeout_s);
  int status = 0;
  while (Clock::now() < deadline) {
    if (::waitpid(pid, &status, WNOHANG) == pid)
      return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  ::kill(-pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

std::string quoted(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

// Microseconds: the key a frame is matched by (its stamp survives the double <-> ros::Time
// conversions on the way to the micro second).
long long key_of(double t) { return std::llround(t * 1e6); }

struct Corpus {
  std::vector<RgbdFrame> frames;
  std::string name;
  std::string camera;  // the server's camera keys for these frames
};

Corpus load_corpus(PluginLoader& loader, size_t wanted, bool sim) {
  Corpus c;
  const fs::path seven = fs::path(WISP_DATA_DIR) / "rgbd" / "7scenes";
  if (!sim && !fs::exists(seven / "frame-000000.depth.png"))
    std::cout << "7-Scenes frames not found in " << seven.string()
              << ": using the simulator's corridor instead\n";
  if (!sim && fs::exists(seven / "frame-000000.depth.png")) {
    auto png = make_codec(loader, "codec_png", "format: png");
    auto jpg = make_codec(loader, "codec_png", "format: jpeg");
    auto load = [&](const Codec& codec, const fs::path& file, PixelFormat f) {
      std::ifstream in(file, std::ios::binary);
      Image enc;
      enc.format = f;
      enc.encoding = codec.encoding();
      enc.data = std::make_shared<std::vector<uint8_t>>((std::istreambuf_iterator<char>(in)),
                                                       std::istreambuf_iterator<char>());
      return codec.decode(enc);
    };
    for (size_t i = 0; i < wanted; ++i) {
      char stem[32];
      std::snprintf(stem, sizeof stem, "frame-%06zu", i);
      if (!fs::exists(seven / (std::string(stem) + ".depth.png"))) break;
      RgbdFrame f;
      f.depth = load(*png, seven / (std::string(stem) + ".depth.png"), PixelFormat::kDepth16);
      f.color = load(*jpg, seven / (std::string(stem) + ".color.jpg"), PixelFormat::kRgb8);
      c.frames.push_back(std::move(f));
    }
    c.name = "7-Scenes frames";
    c.camera = "{fx: 585, fy: 585, cx: 320, cy: 240}";  // camera-intrinsics.txt
    return c;
  }
  auto root = std::make_shared<ConfigNode>(parse_config_string(
      "world: {file: " + std::string(WISP_SOURCE_DIR) + "/config/worlds/corridor.yaml, "
      "waypoints: [[31, 5.2], [36.8, 5.2], [36.8, 15.8], [31, 15.8]]}\n"
      "robot: {speed_mps: 0.6, turn_rate_rps: 0.5, laps: 1, max_duration_s: " +
          std::to_string(wanted / 30.0 + 1) + "}\n"
      "range: {enabled: false}\ncamera: {enabled: true, rate_hz: 30, width: 640, height: 480}\n",
      "bench"));
  const FoundPlugin& p = loader.find("sim", PluginKind::kSource);
  p.descriptor->schema().validate(*root, "sim");
  auto src = loader.create<Source>(p, Config(root, root.get(), "sim", 1));
  src->start();
  while (c.frames.size() < wanted) {
    auto s = src->next();
    if (!s) break;
    if (const auto* f = s->as<RgbdFrame>()) c.frames.push_back(*f);
  }
  src->stop();
  c.name = "sim corridor frames";
  const CameraIntrinsics& k = c.frames.empty() ? CameraIntrinsics{} : c.frames[0].intrinsics;
  std::ostringstream cam;
  cam << "{fx: " << k.fx << ", fy: " << k.fy << ", cx: " << k.cx << ", cy: " << k.cy << "}";
  c.camera = cam.str();
  return c;
}

// What one codec's run measured.
struct Result {
  size_t sent = 0, dropped = 0, poses = 0, tracked = 0;
  std::vector<double> capture_to_pose_ms, encode_ms;
  // Capture -> pose and in-line mapping of the keyframes, and capture -> pose of the others.
  std::vector<double> keyframe_pose_ms, keyframe_mapping_ms, other_pose_ms;
  std::map<std::string, std::vector<double>> stages;  // stage -> ms, one a frame
  std::vector<std::pair<double, std::string>> slowest;  // capture -> pose ms, its stages
  bool ok = false;
  std::string why;
};

const std::vector<std::string> kStages = {"link",     "queue",   "reorder", "ready",
                                          "tracking", "mapping", "other",   "publish"};

// `bag` empty: live, from the robot over ros_bridge; else that bag, played at real rate.
// What the server runs: the graph's mode and vision_orb's local BA (joined at each keyframe,
// or background).
struct ServerChoices {
  std::string estimator = "sliding_window";
  std::string ba_mode = "inline";
};

std::string server_config(const LinkCodec& codec, const std::string& camera, const std::string& prefix,
                          const ServerChoices& choices, const std::string& bag) {
  const bool raw = codec.depth == "raw";
  std::ostringstream y;
  y << "run: {name: pose_latency, seed: 1}\n"
    << "sources:\n";
  if (!bag.empty())
    y << "  - type: rosbag\n"
      << "    path: " << bag << "\n"
      << "    speed: 1\n"
      << "    rgbd: {color_topic: " << prefix << "/color, depth_topic: " << prefix << "/depth, "
      << "color_format: rgb}\n"
      << "    camera: " << camera << "\n";
  else
    y << "  - type: ros_bridge\n"
    << "    node_name: bench_pose_latency_server\n"
    << "    idle_timeout_s: 10\n"
    << "    start_timeout_s: 120\n"
    << "    end_topic: " << prefix << "/end\n"
    << "    poses: {}\n"
    << "    wifi: {topic: \"\"}\n"
    << "    rgbd: {color_topic: " << prefix << "/color, depth_topic: " << prefix << "/depth, "
    << "color_transport: " << (raw ? "raw" : "compressed")
    << ", depth_transport: " << (raw ? "raw" : "compressedDepth") << ", color_format: rgb}\n"
    << "    camera: " << camera << "\n";
  y << "codecs:\n"
    << "  - {type: codec_rvl}\n"
    << "  - {type: codec_png}\n"
    << "  - {type: codec_png, name: jpeg, format: jpeg}\n"
    << "sensors:\n"
    << "  - {type: vision_orb, inputs: [rgbd], ba: {mode: " << choices.ba_mode << "}}\n"
    << "  - {type: ros_publisher, node_name: bench_pose_latency_server, tf: false, "
    << "pose_topic: " << prefix << "/pose, path_topic: " << prefix << "/path, map_topic: "
    << prefix << "/aps, stages_topic: " << prefix << "/pose_stages, wait_subscribers_s: 30}\n"
    << "estimator: {type: graph, pose: se3, mode: " << choices.estimator << "}\n"
    << "outputs: {plots: false}\n";
  return y.str();
}

// The server's side of one run, seen from this process: its process, what it sends back.
struct Server {
  pid_t pid = -1;
  fs::path out, log;
  std::mutex mu;
  std::map<long long, double> pose_at;  // capture stamp (us) -> pose received, wall s
  std::map<long long, json> stages_of;  // capture stamp (us) -> the frame's stages
  ros::Subscriber pose_sub, stages_sub;

  void start(ros::NodeHandle& nh, const std::string& prefix, const std::string& config_text,
             const fs::path& dir) {
    fs::create_directories(dir);
    const fs::path config = dir / "server.yaml";
    std::ofstream(config) << config_text;
    out = dir / "out";
    log = dir / "server.log";
    pose_sub = nh.subscribe<geometry_msgs::PoseStamped>(
        prefix + "/pose", 1000, [this](const geometry_msgs::PoseStampedConstPtr& m) {
          const double now = live_stages::wall_now();
          std::lock_guard<std::mutex> lock(mu);
          pose_at.emplace(key_of(ros1::to_seconds(m->header.stamp)), now);
        }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    stages_sub = nh.subscribe<std_msgs::String>(
        prefix + "/pose_stages", 1000, [this](const std_msgs::StringConstPtr& m) {
          json j = json::parse(m->data, nullptr, false);
          if (j.is_discarded() || !j.contains("t")) return;
          const long long k = key_of(j["t"].get<double>());
          std::lock_guard<std::mutex> lock(mu);
          stages_of[k] = std::move(j);
        }, ros::VoidConstPtr(), ros::TransportHints().tcpNoDelay());
    pid = spawn("exec " + quoted(WISP_EXE) + " run " + quoted(config.string()) +
                " --quiet --output " + quoted(out.string()) + " > " + quoted(log.string()) + " 2>&1");
  }

  bool exited() {
    int status = 0;
    return ::waitpid(pid, &status, WNOHANG) == pid;
  }

  // Waits for the run to end and reads its metrics into `res` (res.why when it failed).
  bool finish(Result& res, json& metrics) {
    const int rc = wait_for(pid, 300);
    std::this_thread::sleep_for(std::chrono::milliseconds(300));  // the last poses' callbacks
    pose_sub.shutdown();
    stages_sub.shutdown();
    if (rc != 0) {
      res.why = "the server exited with " + std::to_string(rc) + ": " + log.string();
      return false;
    }
    try {
      metrics = json::parse(std::ifstream(out / "metrics.json"));
    } catch (const std::exception& e) {
      res.why = std::string("metrics.json unreadable: ") + e.what();
      return false;
    }
    return true;
  }
};

// Capture -> pose and the stages of each frame sent (`stamps`). A frame's capture is its
// stamp live; from a bag, when the replay had it due (its "received" stage).
void collect(Server& server, const std::vector<double>& stamps, bool from_bag, Result& res) {
  std::lock_guard<std::mutex> lock(server.mu);
  for (const double stamp : stamps) {
    const long long k = key_of(stamp);
    const auto p = server.pose_at.find(k);
    const auto s = server.stages_of.find(k);
    double capture = stamp;
    if (from_bag) {
      if (s == server.stages_of.end()) continue;
      capture = s->second.value("received", 0.0);  // when it was due
    }
    if (p != server.pose_at.end()) {
      ++res.poses;
      res.capture_to_pose_ms.push_back(1000 * (p->second - capture));
    }
    if (s == server.stages_of.end()) continue;
    const json& j = s->second;
    const double received = j.value("received", 0.0), paired = j.value("paired", 0.0),
                 released = j.value("released", 0.0), handed = j.value("handed", 0.0),
                 updated = j.value("updated", 0.0), tracking = j.value("tracking_ms", 0.0),
                 mapping = j.value("mapping_ms", 0.0);
    if (received <= 0 || paired <= 0 || released <= 0 || handed <= 0) continue;
    std::map<std::string, double> st = {
        {"link", 1000 * (received - capture)},   {"queue", 1000 * (paired - received)},
        {"reorder", 1000 * (released - paired)}, {"ready", 1000 * (handed - released)},
        {"tracking", tracking},                  {"mapping", mapping},
        {"other", 1000 * (updated - handed) - tracking - mapping}};
    if (p != server.pose_at.end()) st["publish"] = 1000 * (p->second - updated);
    const bool keyframe = j.value("keyframe", false);
    if (keyframe) res.keyframe_mapping_ms.push_back(mapping);
    if (p != server.pose_at.end())
      (keyframe ? res.keyframe_pose_ms : res.other_pose_ms).push_back(1000 * (p->second - capture));
    std::ostringstream line;
    line << std::fixed << std::setprecision(1);
    // From a bag a frame is due, received, paired and released at once: no such stages.
    if (from_bag) st.erase("link"), st.erase("queue"), st.erase("reorder");
    for (const auto& name : kStages) {
      if (!st.count(name)) continue;
      res.stages[name].push_back(st[name]);
      line << " " << name << " " << st[name];
    }
    if (p != server.pose_at.end()) res.slowest.emplace_back(1000 * (p->second - capture), line.str());
  }
  std::sort(res.slowest.begin(), res.slowest.end(), std::greater<>());
  res.slowest.resize(std::min<size_t>(res.slowest.size(), 3));
}

void count_tracked(const json& metrics, Result& res) {
  res.tracked = static_cast<size_t>(metrics["sensors"]["vision_orb"].value("frames", 0.0));
  res.dropped = res.sent > res.tracked ? res.sent - res.tracked : 0;
}

// Live: this process streams the frames to a ros_bridge server. With `bag`, what was sent is
// also written there afterwards (record time = capture stamp), for --play-bags.
Result run_live(ros::NodeHandle& nh, PluginLoader& loader, const LinkCodec& codec,
                const Corpus& corpus, double fps, const ServerChoices& choices,
                const fs::path& dir, const std::string& bag) {
  Result res;
  const std::string prefix = "/bench/" + codec.topic;
  Server server;
  server.start(nh, prefix, server_config(codec, corpus.camera, prefix, choices, ""), dir);
  const bool raw = codec.depth == "raw";
  ros::Publisher color_pub = raw ? nh.advertise<sensor_msgs::Image>(prefix + "/color", 100)
                                 : nh.advertise<sensor_msgs::CompressedImage>(prefix + "/color", 100);
  ros::Publisher depth_pub = raw ? nh.advertise<sensor_msgs::Image>(prefix + "/depth", 100)
                                 : nh.advertise<sensor_msgs::CompressedImage>(prefix + "/depth", 100);
  ros::Publisher end_pub = nh.advertise<std_msgs::String>(prefix + "/end", 1, true);
  // The server is ready once it subscribed to the images and we to its pose.
  for (int i = 0; i < 1200; ++i) {
    if (color_pub.getNumSubscribers() > 0 && depth_pub.getNumSubscribers() > 0 &&
        server.pose_sub.getNumPublishers() > 0 && server.stages_sub.getNumPublishers() > 0)
      break;
    if (server.exited()) {
      res.why = "the server exited before subscribing: " + server.log.string();
      return res;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  if (depth_pub.getNumSubscribers() == 0 || server.stages_sub.getNumPublishers() == 0) {
    res.why = "the server did not connect within 60 s: " + server.log.string();
    ::kill(-server.pid, SIGTERM);
    wait_for(server.pid, 10);
    return res;
  }
  std::this_thread::sleep_for(std::chrono::seconds(1));  // connections just made: let them settle

  auto jpeg = make_codec(loader, "codec_png", "format: jpeg\nquality: 90");
  auto png = make_codec(loader, "codec_png", "format: png\nlevel: 1");
  auto rvl = make_codec(loader, "codec_rvl", "framing: ros");
  const Codec* depth_codec = codec.depth == "rvl" ? rvl.get() : png.get();
  ros1::PairEncoder encoder;
  std::vector<double> sent_stamps;
  // Kept for the bag only when one is asked for (written after the timed run).
  std::vector<std::pair<sensor_msgs::Image, sensor_msgs::Image>> raw_sent;
  std::vector<std::pair<sensor_msgs::CompressedImage, sensor_msgs::CompressedImage>> encoded_sent;
  const auto start = Clock::now();
  for (size_t i = 0; i < corpus.frames.size(); ++i) {
    std::this_thread::sleep_until(
        start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(i / fps)));
    const RgbdFrame& f = corpus.frames[i];
    const double stamp = std::llround(live_stages::wall_now() * 1e6) * 1e-6;  // capture
    const auto e0 = Clock::now();
    if (raw) {
      auto c = ros1::to_image_msg(f.color, stamp, "camera");
      auto d = ros1::to_image_msg(f.depth, stamp, "camera");
      res.encode_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - e0).count());
      color_pub.publish(c);
      depth_pub.publish(d);
      if (!bag.empty()) raw_sent.emplace_back(std::move(c), std::move(d));
    } else {
      auto both = encoder.encode(jpeg.get(), f.color, depth_codec, f.depth);
      auto c = ros1::to_compressed_msg(both.color, stamp, "camera");
      auto d = ros1::to_compressed_msg(both.depth, stamp, "camera");
      res.encode_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - e0).count());
      color_pub.publish(c);
      depth_pub.publish(d);
      if (!bag.empty()) encoded_sent.emplace_back(std::move(c), std::move(d));
    }
    sent_stamps.push_back(stamp);
  }
  res.sent = sent_stamps.size();
  std_msgs::String end;
  end.data = std::to_string(res.sent);
  end_pub.publish(end);
  json metrics;
  if (!server.finish(res, metrics)) return res;
  count_tracked(metrics, res);
  collect(server, sent_stamps, false, res);
  if (!bag.empty()) {
    rosbag::Bag out;
    out.open(bag + ".tmp", rosbag::bagmode::Write);
    for (const auto& [c, d] : raw_sent) {
      out.write(prefix + "/color", c.header.stamp, c);
      out.write(prefix + "/depth", d.header.stamp, d);
    }
    for (const auto& [c, d] : encoded_sent) {
      out.write(prefix + "/color", c.header.stamp, c);
      out.write(prefix + "/depth", d.header.stamp, d);
    }
    out.close();
    fs::rename(bag + ".tmp", bag);
  }
  res.ok = true;
  return res;
}

// Offline: the bag a live run recorded, played at real rate through the rosbag source.
Result run_bag(ros::NodeHandle& nh, const LinkCodec& codec, const std::string& camera,
               const ServerChoices& choices, const fs::path& dir, const std::string& bag) {
  Result res;
  const std::string prefix = "/bench/" + codec.topic;
  std::vector<double> stamps;
  {
    rosbag::Bag in;
    in.open(bag, rosbag::bagmode::Read);
    rosbag::View view(in, rosbag::TopicQuery(std::vector<std::string>{prefix + "/color"}));
    for (const rosbag::MessageInstance& m : view) stamps.push_back(ros1::to_seconds(m.getTime()));
  }
  res.sent = stamps.size();
  Server server;
  server.start(nh, prefix, server_config(codec, camera, prefix, choices, bag), dir);
  json metrics;
  if (!server.finish(res, metrics)) return res;
  count_tracked(metrics, res);
  collect(server, stamps, true, res);
  res.ok = true;
  return res;
}


}  // namespace

int main(int argc, char** argv) {
  size_t frames = 300;
  double fps = 30;
  bool sim = false;
  std::string json_file, keep, record_bags, play_bags;
  ServerChoices choices;
  std::vector<std::string> wanted = {"rvl+jpeg", "png+jpeg", "raw"};
  const char* usage =
      "usage: bench_ros_pose_latency [--frames N] [--fps F] [--codecs rvl+jpeg,png+jpeg,raw] "
      "[--sim] [--estimator sliding_window|batch] [--ba inline|background] [--json FILE] [--keep DIR] "
      "[--record-bags DIR | --play-bags DIR]\n";
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    const bool has_value = i + 1 < argc;
    if (f == "--sim") sim = true;
    else if (f == "--frames" && has_value) frames = std::stoul(argv[++i]);
    else if (f == "--fps" && has_value) fps = std::stod(argv[++i]);
    else if (f == "--json" && has_value) json_file = argv[++i];
    else if (f == "--keep" && has_value) keep = argv[++i];
    else if (f == "--estimator" && has_value) choices.estimator = argv[++i];
    else if (f == "--ba" && has_value) choices.ba_mode = argv[++i];
    else if (f == "--record-bags" && has_value) record_bags = argv[++i];
    else if (f == "--play-bags" && has_value) play_bags = argv[++i];
    else if (f == "--codecs" && has_value) {
      wanted.clear();
      std::istringstream list(argv[++i]);
      for (std::string c; std::getline(list, c, ',');) wanted.push_back(c);
    } else {
      std::cerr << "bench_ros_pose_latency: unknown option '" << f << "'\n" << usage;
      return 2;
    }
  }
  std::vector<LinkCodec> codecs;
  for (const std::string& w : wanted) {
    const auto it = std::find_if(kCodecs.begin(), kCodecs.end(), [&](const LinkCodec& c) { return c.name == w; });
    if (it == kCodecs.end()) {
      std::cerr << "bench_ros_pose_latency: unknown codec '" << w << "' (rvl+jpeg, png+jpeg, raw)\n";
      return 2;
    }
    codecs.push_back(*it);
  }
  if (choices.ba_mode != "inline" && choices.ba_mode != "background") {
    std::cerr << "bench_ros_pose_latency: --ba is inline or background\n";
    return 2;
  }
  if (choices.estimator != "sliding_window" && choices.estimator != "batch") {
    std::cerr << "bench_ros_pose_latency: --estimator is sliding_window or batch\n";
    return 2;
  }

  const fs::path home = keep.empty() ? fs::temp_directory_path() /
                                           ("bench_ros_pose_latency_" + std::to_string(::getpid()))
                                     : fs::path(keep);
  fs::create_directories(home);
  pid_t master = -1;
  if (!std::getenv("ROS_MASTER_URI") || std::string(std::getenv("ROS_MASTER_URI")).empty()) {
    const int port = free_port();
    const std::string uri = "http://127.0.0.1:" + std::to_string(port);
    ::setenv("ROS_MASTER_URI", uri.c_str(), 1);
    ::setenv("ROS_IP", "127.0.0.1", 1);
    ::setenv("ROS_HOME", (home / "ros_home").c_str(), 1);
    master = spawn("exec rosmaster --core -p " + std::to_string(port) + " > " +
                   quoted((home / "rosmaster.log").string()) + " 2>&1");
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }

  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  Corpus corpus;
  if (play_bags.empty()) {
    corpus = load_corpus(loader, frames, sim);
    if (corpus.frames.empty()) {
      std::cerr << "bench_ros_pose_latency: no frames\n";
      return 1;
    }
    if (corpus.frames.size() < frames)
      std::cout << "only " << corpus.frames.size() << " frames available\n";
  } else {
    std::ifstream about(fs::path(play_bags) / "frames.txt");
    std::getline(about, corpus.name);
    std::getline(about, corpus.camera);
    if (corpus.camera.empty()) {
      std::cerr << "bench_ros_pose_latency: " << play_bags
                << "/frames.txt missing: record the bags with --record-bags first\n";
      return 2;
    }
  }
  if (!record_bags.empty()) {
    fs::create_directories(record_bags);
    std::ofstream(fs::path(record_bags) / "frames.txt") << corpus.name << "\n" << corpus.camera << "\n";
  }

  ros::M_string remap;
  ros::init(remap, "bench_pose_latency_robot", ros::init_options::NoSigintHandler);
  ros::NodeHandle nh;
  ros::AsyncSpinner spinner(1);
  spinner.start();
  std::map<std::string, Result> results;
  for (const LinkCodec& c : codecs) {
    if (!play_bags.empty()) {
      const fs::path bag = fs::path(play_bags) / (c.topic + ".bag");
      if (!fs::exists(bag)) {
        results[c.name].why = "no bag " + bag.string() + " (record it with --record-bags)";
      } else {
        results[c.name] = run_bag(nh, c, corpus.camera, choices, home / c.topic, bag.string());
      }
    } else {
      const std::string bag =
          record_bags.empty() ? "" : (fs::path(record_bags) / (c.topic + ".bag")).string();
      results[c.name] = run_live(nh, loader, c, corpus, fps, choices, home / c.topic, bag);
    }
    if (!results[c.name].ok) std::cout << c.name << ": " << results[c.name].why << "\n";
  }
  spinner.stop();
  if (master > 0) {
    ::kill(-master, SIGTERM);
    wait_for(master, 10);
  }

  if (play_bags.empty())
    std::cout << "capture -> pose over ROS on loopback: " << corpus.frames.size() << " "
              << corpus.name << " 640x480 offered at " << fps << " fps; server: ros_bridge -> "
              << "vision_orb (local BA " << choices.ba_mode << ") -> ros_publisher, graph "
              << choices.estimator << "\n";
  else
    std::cout << "due -> pose offline: the bags of " << play_bags << " (" << corpus.name
              << ") played at real rate; server: rosbag -> vision_orb (local BA " << choices.ba_mode
              << ") -> ros_publisher, graph "
              << choices.estimator << " (a frame counts from when it was due: no link, no ordering)\n";
  std::cout << "  codec       sent  tracked  dropped  poses   capture->pose ms: median    p95    p99    max\n";
  json doc = json::object();
  for (const LinkCodec& c : codecs) {
    const Result& r = results[c.name];
    if (!r.ok) continue;
    const auto& v = r.capture_to_pose_ms;
    std::cout << "  " << std::left << std::setw(10) << c.name << std::right << std::setw(6) << r.sent
              << std::setw(9) << r.tracked << std::setw(9) << r.dropped << std::setw(7) << r.poses
              << std::fixed << std::setprecision(1) << std::setw(25) << pct(v, 0.5) << std::setw(7)
              << pct(v, 0.95) << std::setw(7) << pct(v, 0.99) << std::setw(7)
              << (v.empty() ? 0 : *std::max_element(v.begin(), v.end())) << "\n";
    json stages = json::object();
    if (!r.encode_ms.empty()) stages["encode"] = summary(r.encode_ms);
    for (const auto& name : kStages)
      if (r.stages.count(name)) stages[name] = summary(r.stages.at(name));
    doc[c.name] = {{"capture_to_pose_ms", summary(v)},
                   {"frames_dropped", r.dropped},
                   {"frames_sent", r.sent},
                   {"poses_received", r.poses},
                   {"stages_ms", stages}};
  }
  std::cout << "\n  stages, ms median / p99 (they add up to capture -> pose; encode is part of link"
            << (play_bags.empty() ? "" : "; from a bag, ready: how late the run took a frame after it was due")
            << ")\n";
  std::cout << "  codec     " << std::setw(15) << "encode";
  for (const auto& name : kStages) std::cout << std::setw(15) << name;
  std::cout << "\n";
  auto cell = [](const std::vector<double>& v) {
    std::ostringstream o;
    o << std::fixed << std::setprecision(1) << std::setw(6) << pct(v, 0.5) << " /" << std::setw(6)
      << pct(v, 0.99);
    return o.str();
  };
  for (const LinkCodec& c : codecs) {
    const Result& r = results[c.name];
    if (!r.ok) continue;
    std::cout << "  " << std::left << std::setw(8) << c.name << std::right << std::setw(15)
              << (r.encode_ms.empty() ? "-" : cell(r.encode_ms));
    for (const auto& name : kStages)
      std::cout << std::setw(15) << (r.stages.count(name) ? cell(r.stages.at(name)) : "-");
    std::cout << "\n";
  }
  std::cout << "\n  keyframes against the other frames, ms median / p99 (local BA " << choices.ba_mode
            << ")\n";
  std::cout << "  codec     keyframes  mapping at a keyframe  capture->pose keyframes  others\n";
  for (const LinkCodec& c : codecs) {
    const Result& r = results[c.name];
    if (!r.ok) continue;
    std::cout << "  " << std::left << std::setw(8) << c.name << std::right << std::setw(11)
              << r.keyframe_mapping_ms.size() << std::setw(23) << cell(r.keyframe_mapping_ms)
              << std::setw(25) << cell(r.keyframe_pose_ms) << std::setw(16) << cell(r.other_pose_ms)
              << "\n";
  }
  std::cout << "\n  slowest frames, capture -> pose ms: stages\n";
  for (const LinkCodec& c : codecs)
    for (const auto& [ms, line] : results[c.name].slowest)
      std::cout << "  " << std::left << std::setw(8) << c.name << std::right << std::fixed
                << std::setprecision(1) << std::setw(7) << ms << ":" << line << "\n";
  if (!json_file.empty()) write_file_atomically(json_file, json_text(doc) + "\n");
  if (keep.empty()) fs::remove_all(home);
  for (const LinkCodec& c : codecs)
    if (!results[c.name].ok) return 1;
  return 0;
}
