// bench_ros_link: the remote-SLAM thesis's table over ROS on loopback. 640x480 RGB-D frames
// of the simulator are published at 30 fps by one node (this process) and received by another
// (a child process), for each depth encoding: raw (colour raw too), PNG level 1, PNG level 9,
// RVL (colour JPEG q90 with all three). Per encoding: Mbit/s on the wire, frames/s delivered
// (both images in and decoded), encode ms per frame (colour + depth), end-to-end latency
// (capture -> received and decoded) median and p99. Starts its own rosmaster on a free
// loopback port unless ROS_MASTER_URI is set.
//
// A second table splits each stream's time into stages (encode, publish, transport, callback
// queue, decode). Colour and depth are encoded at once (as `wisp stream` does) unless
// --serial-encode.
//
//   ./build-ros/bench/ros_link/bench_ros_link [--frames N] [--seconds S] [--fps F] [--sim]
//                                              [--serial-encode]
#include <arpa/inet.h>
#include <geometry_msgs/PoseStamped.h>
#include <netinet/in.h>
#include <ros/ros.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>
#include <signal.h>
#include <std_msgs/String.h>
#include <sys/socket.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "link_bench_support.hpp"
#include "loader.hpp"
#include "pair_encoder.hpp"
#include "ros_messages.hpp"
#include "wisp/codec.hpp"
#include "wisp/source.hpp"

namespace {

using namespace wisp;
using wisp::bench::free_port;
using wisp::bench::make_codec;
using wisp::bench::pct;
using Clock = std::chrono::steady_clock;

struct Mode {
  std::string name;   // topic-safe
  std::string label;  // table row
  std::string color;  // "", "jpeg"
  std::string depth;  // "", "png1", "png9", "rvl"
};
const std::vector<Mode> kModes = {{"raw", "raw (16-bit + RGB8)", "", ""},
                                  {"png1", "PNG 1 + JPEG", "jpeg", "png1"},
                                  {"png9", "PNG 9 + JPEG", "jpeg", "png9"},
                                  {"rvl", "RVL + JPEG", "jpeg", "rvl"}};


double wall_now() {
  return std::chrono::duration<double>(std::chrono::system_clock::now().time_since_epoch()).count();
}



// ---- the receiving node (child process): decodes, measures, writes one line a mode ----------

struct Received {
  std::map<double, int> parts;  // capture stamp -> images in (2: frame complete)
  std::vector<double> latency_ms;
  // Per message: capture -> read off the socket (encode + publish + transport), read -> its
  // callback starts (the callback queue's wait), the callback's conversion and decode.
  std::vector<double> to_receipt_ms, queue_ms, decode_ms;
  std::map<double, std::string> part_stages;            // capture stamp -> its first image's
  std::vector<std::pair<double, std::string>> slowest;  // latency ms, stamp and both images'
  size_t frames = 0;
  double first = 0, last = 0;
};

int receiver(int out_fd) {
  ros::M_string remap;
  ros::init(remap, "bench_ros_link_server", ros::init_options::NoSigintHandler);
  ros::NodeHandle nh;
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  auto rvl = make_codec(loader, "codec_rvl", "framing: ros");
  auto png = make_codec(loader, "codec_png", "format: png");
  auto jpeg = make_codec(loader, "codec_png", "format: jpeg");
  std::mutex mu;
  std::map<std::string, Received> got;
  bool done = false;
  auto arrive = [&](const std::string& mode, const char* what, double stamp, double receipt,
                    double start) {
    const double now = wall_now();
    std::lock_guard<std::mutex> lock(mu);
    Received& r = got[mode];
    r.to_receipt_ms.push_back(1000 * (receipt - stamp));
    r.queue_ms.push_back(1000 * (start - receipt));
    r.decode_ms.push_back(1000 * (now - start));
    char stages[160];
    std::snprintf(stages, sizeof stages, " %s read %.2f queue %.2f decode %.2f", what,
                  1000 * (receipt - stamp), 1000 * (start - receipt), 1000 * (now - start));
    if (++r.parts[stamp] != 2) {
      r.part_stages[stamp] = stages;
      return;
    }
    char key[64];
    std::snprintf(key, sizeof key, "%.6f", stamp);
    r.slowest.emplace_back(1000 * (now - stamp), key + r.part_stages[stamp] + stages);
    r.part_stages.erase(stamp);
    r.latency_ms.push_back(1000 * (now - stamp));
    if (r.frames++ == 0) r.first = now;
    r.last = now;
    r.parts.erase(stamp);
  };
  std::vector<ros::Subscriber> subs;
  const auto hints = ros::TransportHints().tcpNoDelay();
  for (const Mode& m : kModes) {
    const std::string name = m.name;
    // MessageEvent callbacks: they carry the time roscpp read the message off the socket.
    if (m.color.empty()) {
      for (const char* what : {"color", "depth"}) {
        using Event = ros::MessageEvent<sensor_msgs::Image const>;
        ros::SubscribeOptions ops;
        ops.initByFullCallbackType<const Event&>(
            "/bench/" + name + "/" + what, 200, [&, name, what](const Event& ev) {
              const double start = wall_now();
              const Image img = ros1::from_image_msg(*ev.getMessage(), 0.001, what);  // the copy a consumer makes
              (void)img;
              arrive(name, what, ros1::to_seconds(ev.getMessage()->header.stamp),
                     ev.getReceiptTime().toSec(), start);
            });
        ops.transport_hints = hints;
        subs.push_back(nh.subscribe(ops));
      }
    } else {
      for (const char* what : {"color", "depth"}) {
        using Event = ros::MessageEvent<sensor_msgs::CompressedImage const>;
        ros::SubscribeOptions ops;
        ops.initByFullCallbackType<const Event&>(
            "/bench/" + name + "/" + what, 200, [&, name, what](const Event& ev) {
              const double start = wall_now();
              const Image enc = ros1::from_compressed_msg(*ev.getMessage(), PixelFormat::kRgb8, 0.001, what);
              const Image raw = (enc.encoding == "rvl" ? rvl : enc.encoding == "png" ? png : jpeg)->decode(enc);
              (void)raw;
              arrive(name, what, ros1::to_seconds(ev.getMessage()->header.stamp),
                     ev.getReceiptTime().toSec(), start);
            });
        ops.transport_hints = hints;
        subs.push_back(nh.subscribe(ops));
      }
    }
  }
  subs.push_back(nh.subscribe<std_msgs::String>("/bench/done", 10, [&](const std_msgs::StringConstPtr&) {
    std::lock_guard<std::mutex> lock(mu);
    done = true;
  }));
  ros::AsyncSpinner spinner(2);
  spinner.start();
  for (int i = 0; i < 6000; ++i) {
    {
      std::lock_guard<std::mutex> lock(mu);
      if (done) break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  spinner.stop();
  std::lock_guard<std::mutex> lock(mu);
  std::string text;
  for (const Mode& m : kModes) {
    const Received& r = got[m.name];
    char line[512];
    std::snprintf(line, sizeof line, "%s %zu %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f %.6f\n",
                  m.name.c_str(), r.frames,
                  r.frames > 1 ? (r.frames - 1) / (r.last - r.first) : 0.0,
                  pct(r.latency_ms, 0.5), pct(r.latency_ms, 0.99), pct(r.to_receipt_ms, 0.5),
                  pct(r.to_receipt_ms, 0.99), pct(r.queue_ms, 0.5), pct(r.queue_ms, 0.99),
                  pct(r.decode_ms, 0.5), pct(r.decode_ms, 0.99));
    text += line;
  }
  // The three slowest frames of each stream, stage by stage.
  for (const Mode& m : kModes) {
    auto slowest = got[m.name].slowest;
    std::sort(slowest.begin(), slowest.end(), std::greater<>());
    for (size_t i = 0; i < std::min<size_t>(3, slowest.size()); ++i) {
      char lat[32];
      std::snprintf(lat, sizeof lat, "%.2f", slowest[i].first);
      text += "slow " + m.name + " " + lat + " " + slowest[i].second + "\n";
    }
  }
  if (::write(out_fd, text.data(), text.size()) < 0) return 1;
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  size_t frames = 150;
  bool sim_corpus = false;
  double seconds = 10, fps = 30;
  bool serial = false;  // encode colour then depth (default: both at once, PairEncoder)
  for (int i = 1; i < argc; ++i) {
    const std::string f = argv[i];
    const bool has_value = i + 1 < argc;
    if (f == "--sim") sim_corpus = true;
    else if (f == "--serial-encode") serial = true;
    else if (f == "--frames" && has_value) frames = std::stoul(argv[++i]);
    else if (f == "--seconds" && has_value) seconds = std::stod(argv[++i]);
    else if (f == "--fps" && has_value) fps = std::stod(argv[++i]);
    else {
      std::cerr << "bench_ros_link: unknown option '" << f
                << "' (expected --frames N, --seconds S, --fps F, --sim, --serial-encode)\n";
      return 2;
    }
  }
  const std::string home = (std::filesystem::temp_directory_path() /
                            ("bench_ros_link_" + std::to_string(::getpid()))).string();
  std::filesystem::create_directories(home);
  pid_t master = -1;
  if (!std::getenv("ROS_MASTER_URI") || std::string(std::getenv("ROS_MASTER_URI")).empty()) {
    const int port = free_port();
    const std::string uri = "http://127.0.0.1:" + std::to_string(port);
    ::setenv("ROS_MASTER_URI", uri.c_str(), 1);
    ::setenv("ROS_IP", "127.0.0.1", 1);
    ::setenv("ROS_HOME", home.c_str(), 1);
    master = ::fork();
    if (master == 0) {
      ::setpgid(0, 0);
      const std::string p = std::to_string(port), log = home + "/rosmaster.log";
      std::freopen(log.c_str(), "w", stdout);
      std::freopen(log.c_str(), "a", stderr);
      ::execlp("rosmaster", "rosmaster", "--core", "-p", p.c_str(), static_cast<char*>(nullptr));
      ::_exit(127);
    }
    std::this_thread::sleep_for(std::chrono::seconds(2));
  }

  // The frames: 7-Scenes (real Kinect, 640x480) from shared/data when there, else the
  // simulator's corridor rendered once up front (its depth is noisier: RVL compresses less).
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  std::vector<RgbdFrame> corpus;
  std::string corpus_name = "7-Scenes frames";
  const std::filesystem::path seven = std::filesystem::path(WISP_DATA_DIR) / "rgbd" / "7scenes";
  if (!sim_corpus && std::filesystem::exists(seven / "frame-000000.depth.png")) {
    auto png = make_codec(loader, "codec_png", "format: png");
    auto jpg = make_codec(loader, "codec_png", "format: jpeg");
    auto load = [&](const Codec& c, const std::filesystem::path& file, PixelFormat f) {
      std::ifstream in(file, std::ios::binary);
      Image enc;
      enc.format = f;
      enc.encoding = c.encoding();
      enc.data = std::make_shared<std::vector<uint8_t>>((std::istreambuf_iterator<char>(in)),
                                                       std::istreambuf_iterator<char>());
      return c.decode(enc);
    };
    for (int i = 0; i < 60; ++i) {
      char stem[32];
      std::snprintf(stem, sizeof stem, "frame-%06d", i);
      if (!std::filesystem::exists(seven / (std::string(stem) + ".depth.png"))) break;
      RgbdFrame f;
      f.depth = load(*png, seven / (std::string(stem) + ".depth.png"), PixelFormat::kDepth16);
      f.color = load(*jpg, seven / (std::string(stem) + ".color.jpg"), PixelFormat::kRgb8);
      corpus.push_back(f);
    }
  }
  if (corpus.empty()) {
    corpus_name = "sim corridor frames";
    auto root = std::make_shared<ConfigNode>(parse_config_string(
        "world: {file: " + std::string(WISP_SOURCE_DIR) + "/config/worlds/corridor.yaml, "
        "waypoints: [[5.2, 5.2], [36.8, 5.2], [36.8, 15.8], [5.2, 15.8]]}\n"
        "range: {enabled: false}\ncamera: {enabled: true, rate_hz: 15}\nrobot: {max_duration_s: 4}\n",
        "bench"));
    const FoundPlugin& p = loader.find("sim", PluginKind::kSource);
    p.descriptor->schema().validate(*root, "sim");
    auto sim = loader.create<Source>(p, Config(root, root.get(), "sim", 1));
    sim->start();
    while (auto s = sim->next())
      if (const auto* f = s->as<RgbdFrame>()) corpus.push_back(*f);
    sim->stop();
  }

  int fds[2];
  if (::pipe(fds) != 0) return 1;
  const pid_t child = ::fork();
  if (child == 0) {
    ::close(fds[0]);
    ::_exit(receiver(fds[1]));
  }
  ::close(fds[1]);
  ros::M_string remap;
  ros::init(remap, "bench_ros_link_robot", ros::init_options::NoSigintHandler);
  ros::NodeHandle nh;
  auto jpeg = make_codec(loader, "codec_png", "format: jpeg\nquality: 90");
  auto png1 = make_codec(loader, "codec_png", "format: png\nlevel: 1");
  auto png9 = make_codec(loader, "codec_png", "format: png\nlevel: 9");
  auto rvl = make_codec(loader, "codec_rvl", "framing: ros");

  struct Sent {
    size_t frames = 0, bytes = 0;
    double seconds = 0;
    std::vector<double> encode_ms, publish_ms;
    std::map<std::string, std::string> stages;  // capture stamp (%.6f) -> encode and publish
  };
  ros1::PairEncoder pair_encoder;
  std::map<std::string, Sent> sent;
  for (const Mode& m : kModes) {
    const bool raw = m.color.empty();
    ros::Publisher cp = raw ? nh.advertise<sensor_msgs::Image>("/bench/" + m.name + "/color", 200)
                            : nh.advertise<sensor_msgs::CompressedImage>("/bench/" + m.name + "/color", 200);
    ros::Publisher dp = raw ? nh.advertise<sensor_msgs::Image>("/bench/" + m.name + "/depth", 200)
                            : nh.advertise<sensor_msgs::CompressedImage>("/bench/" + m.name + "/depth", 200);
    for (int i = 0; i < 200 && (cp.getNumSubscribers() == 0 || dp.getNumSubscribers() == 0); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    // Connections just made: let both ends settle before the timed frames.
    std::this_thread::sleep_for(std::chrono::seconds(1));
    Sent& s = sent[m.name];
    const auto start = Clock::now();
    for (size_t i = 0; i < frames; ++i) {
      const auto due = start + std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(i / fps));
      std::this_thread::sleep_until(due);
      if (std::chrono::duration<double>(Clock::now() - start).count() > seconds) break;
      const RgbdFrame& f = corpus[i % corpus.size()];
      const double stamp = wall_now();  // capture
      double colour_ms = 0;  // of the encode
      const auto e0 = Clock::now();
      if (raw) {
        const auto c = ros1::to_image_msg(f.color, stamp, "camera");
        const auto d = ros1::to_image_msg(f.depth, stamp, "camera");
        s.encode_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - e0).count());
        s.bytes += c.data.size() + d.data.size();
        const auto p0 = Clock::now();
        cp.publish(c);
        dp.publish(d);
        s.publish_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - p0).count());
      } else {
        const Codec& dc = m.depth == "rvl" ? *rvl : m.depth == "png1" ? *png1 : *png9;
        Image ce, de;
        if (serial) {
          ce = jpeg->encode(f.color);
          colour_ms = std::chrono::duration<double, std::milli>(Clock::now() - e0).count();
          de = dc.encode(f.depth);
        } else {
          auto both = pair_encoder.encode(jpeg.get(), f.color, &dc, f.depth);
          ce = std::move(both.color);
          de = std::move(both.depth);
          colour_ms = both.color_ms;
        }
        const auto c = ros1::to_compressed_msg(ce, stamp, "camera");
        const auto d = ros1::to_compressed_msg(de, stamp, "camera");
        s.encode_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - e0).count());
        s.bytes += c.data.size() + d.data.size();
        const auto p0 = Clock::now();
        cp.publish(c);
        dp.publish(d);
        s.publish_ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - p0).count());
      }
      char key[64], stages[96];
      std::snprintf(key, sizeof key, "%.6f", stamp);
      std::snprintf(stages, sizeof stages, "encode %.2f (colour %.2f) publish %.2f",
                    s.encode_ms.back(), colour_ms, s.publish_ms.back());
      s.stages[key] = stages;
      ++s.frames;
    }
    s.seconds = std::chrono::duration<double>(Clock::now() - start).count();
    std::this_thread::sleep_for(std::chrono::seconds(1));  // let the link drain
  }
  ros::Publisher done = nh.advertise<std_msgs::String>("/bench/done", 1, true);
  for (int i = 0; i < 100 && done.getNumSubscribers() == 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  std_msgs::String msg;
  msg.data = "done";
  done.publish(msg);

  std::string text;
  char buf[4096];
  ssize_t n;
  while ((n = ::read(fds[0], buf, sizeof buf)) > 0) text.append(buf, n);
  int status = 0;
  ::waitpid(child, &status, 0);
  if (master > 0) {
    ::kill(-master, SIGTERM);
    ::waitpid(master, &status, 0);
  }
  std::map<std::string, std::vector<double>> rx;
  std::istringstream in(text);
  std::string line;
  std::map<std::string, std::vector<std::string>> slow_frames;  // mode -> receiver's lines
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string name;
    fields >> name;
    if (name == "slow") {
      std::string mode;
      fields >> mode;
      std::string rest;
      std::getline(fields, rest);
      slow_frames[mode].push_back(rest);
      continue;
    }
    std::vector<double>& v = rx[name];
    double x;
    while (fields >> x) v.push_back(x);
    if (v.size() < 10) v.resize(10, 0.0);
  }

  std::cout << "640x480 RGB-D over ROS on loopback, offered at " << fps << " fps (" << frames
            << " frames or " << seconds << " s a row; " << corpus_name << "; colour JPEG q90)\n";
  std::cout << "  (Mbit/s: bytes a frame x the offered rate; sent fps: what the encoder kept up with)\n";
  std::cout << "  stream               Mbit/s  sent fps  delivered fps  delivered  encode ms  "
               "latency ms median  p99\n";
  for (const Mode& m : kModes) {
    const Sent& s = sent[m.name];
    const auto& r = rx[m.name];
    // The link a stream needs at the offered rate: its bytes a frame at `fps`.
    const double mbit = s.frames ? s.bytes * 8.0 / s.frames * fps / 1e6 : 0;
    std::cout << "  " << std::left << std::setw(20) << m.label << std::right << std::fixed
              << std::setprecision(1) << std::setw(7) << mbit << std::setw(10)
              << (s.seconds > 0 ? s.frames / s.seconds : 0) << std::setw(15)
              << (r.empty() ? 0 : r[1]) << std::setw(7) << (r.empty() ? 0 : r[0]) << "/"
              << std::left << std::setw(4) << s.frames << std::right << std::setw(9)
              << std::setprecision(2) << pct(s.encode_ms, 0.5) << std::setw(19)
              << (r.empty() ? 0 : r[2]) << std::setw(7) << (r.empty() ? 0 : r[3]) << "\n";
  }
  // Where a frame's time goes, per message (colour and depth each) but encode and publish,
  // which are per frame; latency runs from capture to the second image of a frame decoded.
  std::cout << "\n  stages, ms median / p99 (" << (serial ? "colour then depth encoded" : "colour and depth encoded at once")
            << "; capture->read: encode + publish + transport until roscpp read it off the socket)\n";
  std::cout << "  stream                 encode        publish   capture->read     queue wait"
               "         decode        latency\n";
  auto cell = [](double med, double p99) {
    std::ostringstream o;
    o << std::fixed << std::setprecision(2) << std::setw(6) << med << " /" << std::setw(6) << p99;
    return o.str();
  };
  for (const Mode& m : kModes) {
    const Sent& s = sent[m.name];
    const auto& r = rx[m.name];
    if (r.empty()) continue;
    std::cout << "  " << std::left << std::setw(20) << m.label << std::right << "  "
              << cell(pct(s.encode_ms, 0.5), pct(s.encode_ms, 0.99)) << "  "
              << cell(pct(s.publish_ms, 0.5), pct(s.publish_ms, 0.99)) << "  "
              << cell(r[4], r[5]) << "  " << cell(r[6], r[7]) << "  " << cell(r[8], r[9]) << "  "
              << cell(r[2], r[3]) << "\n";
  }
  std::cout << "\n  slowest frames, ms (read: capture -> roscpp read the image off the socket)\n";
  for (const Mode& m : kModes)
    for (const std::string& f : slow_frames[m.name]) {
      std::istringstream fields(f);
      std::string stamp;
      double latency = 0;
      fields >> latency >> stamp;
      std::string rest;
      std::getline(fields, rest);
      std::cout << "  " << std::left << std::setw(20) << m.label << std::right << std::fixed
                << std::setprecision(2) << std::setw(7) << latency << ": "
                << sent[m.name].stages[stamp] << " |" << rest << "\n";
    }
  std::filesystem::remove_all(home);
  return 0;
}
