// The TUM RGB-D reader: association by nearest timestamp, ground-truth interpolation, frame
// ranges, bit-exact depth, DataErrors naming file:line, and reading back `wisp simulate`'s export.
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <map>
#include <opencv2/imgcodecs.hpp>
#include <sstream>

#include "datasets_support.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;
using test::data_error_of;
using test::drain;
using test::make_source;

cv::Mat depth_image(int k) {
  cv::Mat d(6, 8, CV_16UC1);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 8; ++x) d.at<uint16_t>(y, x) = static_cast<uint16_t>(1000 * k + 8 * y + x);
  return d;
}

cv::Mat color_image(int k) {
  cv::Mat c(6, 8, CV_8UC3);
  for (int y = 0; y < 6; ++y)
    for (int x = 0; x < 8; ++x) c.at<cv::Vec3b>(y, x) = cv::Vec3b(10 * k, 8 * y, 16 * x);
  return c;
}

bool same_bytes(const Image& img, const cv::Mat& m) {
  const size_t n = m.total() * m.elemSize();
  return img.data && img.data->size() == n && std::memcmp(img.data->data(), m.data, n) == 0;
}

// rgb at 1.00, 1.10, 1.20, 1.30; depth at 1.005, 1.11, 1.25, 1.305: 1.20 has no depth within
// 0.02 s. Ground truth spans [0.95, 1.15]: the frame at 1.30 has none.
struct TumFolder {
  test::TempDir dir;
  TumFolder() {
    fs::create_directories(dir.file("rgb"));
    fs::create_directories(dir.file("depth"));
    const char* rgb_t[] = {"1.000000", "1.100000", "1.200000", "1.300000"};
    const char* depth_t[] = {"1.005000", "1.110000", "1.250000", "1.305000"};
    std::string rgb = "# color images\n# timestamp filename\n", depth = "# depth\n\n";
    for (int k = 0; k < 4; ++k) {
      cv::imwrite(dir.file("rgb/" + std::string(rgb_t[k]) + ".png"), color_image(k));
      cv::imwrite(dir.file("depth/" + std::string(depth_t[k]) + ".png"), depth_image(k));
      rgb += std::string(rgb_t[k]) + " rgb/" + rgb_t[k] + ".png\n";
      depth += std::string(depth_t[k]) + " depth/" + depth_t[k] + ".png\n";
    }
    dir.write("rgb.txt", rgb);
    dir.write("depth.txt", depth);
    // Yaw 0 at 0.95 to yaw 90 degrees at 1.15, x from 0 to 2.
    const double s = std::sqrt(0.5);
    std::ostringstream gt;
    gt.precision(17);
    gt << "# ground truth trajectory\n# timestamp tx ty tz qx qy qz qw\n"
       << "0.95 0 0 1 0 0 0 1\n1.15 2 0 1 0 0 " << s << " " << s << "\n";
    dir.write("groundtruth.txt", gt.str());
  }
  std::string yaml(const std::string& extra = "") const { return "path: " + dir.str() + "\n" + extra; }
};

double yaw(const Pose3& p) { return p.to_pose2().theta; }

TEST(RgbdTum, AssociatesInterpolatesAndReadsDepthBitExact) {
  TumFolder f;
  auto s = make_source("rgbd_tum", f.yaml());
  ASSERT_EQ(s->streams().size(), 2u);
  EXPECT_EQ(s->size_hint(), 5u);
  const auto samples = drain(*s.source);
  ASSERT_EQ(samples.size(), 5u);  // gt, frame (1.00); gt, frame (1.10); frame (1.30)
  test::expect_time_order(samples);
  EXPECT_EQ(samples[0].stream, "groundtruth");
  EXPECT_EQ(samples[1].stream, "rgbd");
  EXPECT_EQ(samples[2].stream, "groundtruth");
  EXPECT_EQ(samples[3].stream, "rgbd");
  EXPECT_EQ(samples[4].stream, "rgbd");
  EXPECT_DOUBLE_EQ(samples[0].t, 1.0);
  EXPECT_DOUBLE_EQ(samples[1].t, 1.0);
  EXPECT_DOUBLE_EQ(samples[3].t, 1.1);
  EXPECT_DOUBLE_EQ(samples[4].t, 1.3);

  const Pose3 g0 = samples[0].as<GroundTruthSample>()->pose;
  EXPECT_NEAR(g0.t.x(), 0.5, 1e-9);
  EXPECT_NEAR(g0.t.z(), 1.0, 1e-9);
  EXPECT_NEAR(yaw(g0), M_PI / 8, 1e-9);
  const Pose3 g1 = samples[2].as<GroundTruthSample>()->pose;
  EXPECT_NEAR(g1.t.x(), 1.5, 1e-9);
  EXPECT_NEAR(yaw(g1), 3 * M_PI / 8, 1e-9);

  const int pair_of[] = {0, 1, 3};  // image k of each frame (colour and depth alike)
  for (int i = 0; i < 3; ++i) {
    const RgbdFrame* fr = samples[i == 0 ? 1 : i == 1 ? 3 : 4].as<RgbdFrame>();
    ASSERT_NE(fr, nullptr);
    EXPECT_EQ(fr->color.format, PixelFormat::kBgr8);
    EXPECT_EQ(fr->depth.format, PixelFormat::kDepth16);
    EXPECT_EQ(fr->color.width, 8);
    EXPECT_EQ(fr->color.height, 6);
    EXPECT_DOUBLE_EQ(fr->depth.depth_unit_m, 1.0 / 5000);
    EXPECT_TRUE(same_bytes(fr->depth, depth_image(pair_of[i]))) << i;
    EXPECT_TRUE(same_bytes(fr->color, color_image(pair_of[i]))) << i;
    EXPECT_DOUBLE_EQ(fr->intrinsics.fx, 517.3);
    EXPECT_DOUBLE_EQ(fr->intrinsics.fy, 516.5);
    EXPECT_DOUBLE_EQ(fr->intrinsics.cx, 318.6);
    EXPECT_DOUBLE_EQ(fr->intrinsics.cy, 255.3);
    EXPECT_EQ(fr->intrinsics.width, 8);
    EXPECT_EQ(fr->intrinsics.height, 6);
  }
}

TEST(RgbdTum, FirstLastDtScaleAndIntrinsicsKeys) {
  TumFolder f;
  auto s = make_source("rgbd_tum", f.yaml("first: 1\nlast: 1\ndepth_scale: 1000\ncamera: ros\ncx: 4\n"));
  auto samples = drain(*s.source);
  ASSERT_EQ(samples.size(), 2u);
  EXPECT_DOUBLE_EQ(samples[1].t, 1.1);
  const RgbdFrame* fr = samples[1].as<RgbdFrame>();
  EXPECT_DOUBLE_EQ(fr->depth.depth_unit_m, 0.001);
  EXPECT_DOUBLE_EQ(fr->intrinsics.fx, 525);
  EXPECT_DOUBLE_EQ(fr->intrinsics.cx, 4);
  EXPECT_DOUBLE_EQ(fr->intrinsics.cy, 239.5);
  EXPECT_TRUE(same_bytes(fr->depth, depth_image(1)));

  // A wider window pairs 1.20 with 1.25; without ground truth only frames are yielded.
  auto s2 = make_source("rgbd_tum", f.yaml("max_dt_s: 0.06\ngroundtruth: false\n"));
  samples = drain(*s2.source);
  ASSERT_EQ(samples.size(), 4u);
  EXPECT_EQ(s2->streams().size(), 1u);
  EXPECT_TRUE(same_bytes(samples[2].as<RgbdFrame>()->depth, depth_image(2)));

  const std::string msg = data_error_of([&] { make_source("rgbd_tum", f.yaml("first: 3\n")); });
  EXPECT_NE(msg.find("no frames"), std::string::npos) << msg;
}

TEST(RgbdTum, MalformedLinesAreDataErrorsNamingFileAndLine) {
  {
    TumFolder f;
    std::ofstream(f.dir.file("rgb.txt"), std::ios::app) << "1.400000\n";  // line 7
    const std::string msg = data_error_of([&] { make_source("rgbd_tum", f.yaml()); });
    EXPECT_NE(msg.find("rgb.txt:7:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("found 1 field"), std::string::npos) << msg;
  }
  {
    TumFolder f;
    std::ofstream(f.dir.file("depth.txt"), std::ios::app) << "1.4x depth/a.png\n";  // line 7
    const std::string msg = data_error_of([&] { make_source("rgbd_tum", f.yaml()); });
    EXPECT_NE(msg.find("depth.txt:7:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("timestamp"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'1.4x'"), std::string::npos) << msg;
  }
  {
    TumFolder f;
    std::ofstream(f.dir.file("groundtruth.txt"), std::ios::app) << "1.2 0 0 0 0 0 zz 1\n";
    const std::string msg = data_error_of([&] { make_source("rgbd_tum", f.yaml()); });
    EXPECT_NE(msg.find("groundtruth.txt:5:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("qz"), std::string::npos) << msg;
    EXPECT_NE(msg.find("'zz'"), std::string::npos) << msg;
  }
  {
    TumFolder f;
    std::ofstream(f.dir.file("groundtruth.txt"), std::ios::app) << "1.2 0 0 0 0 0 1\n";
    const std::string msg = data_error_of([&] { make_source("rgbd_tum", f.yaml()); });
    EXPECT_NE(msg.find("groundtruth.txt:5:"), std::string::npos) << msg;
    EXPECT_NE(msg.find("found 7 field"), std::string::npos) << msg;
  }
  {
    TumFolder f;
    fs::remove(f.dir.file("depth/1.110000.png"));
    auto s = make_source("rgbd_tum", f.yaml());
    EXPECT_TRUE(s->next() && s->next() && s->next());  // frame 1.00 and the pose at 1.10
    const std::string msg = data_error_of([&] { s->next(); });
    EXPECT_NE(msg.find("depth/1.110000.png"), std::string::npos) << msg;
  }
  {
    TumFolder f;
    fs::remove(f.dir.file("groundtruth.txt"));
    const std::string msg = data_error_of([&] { make_source("rgbd_tum", f.yaml()); });
    EXPECT_NE(msg.find("groundtruth.txt"), std::string::npos) << msg;
  }
}

TEST(RgbdTum, ReadsARealTumFrame) {
  WISP_REQUIRE_DATA(dir, "rgbd/tum-frame");
  test::TempDir tmp;
  fs::copy_file(dir + "/TUM_color.png", tmp.file("c.png"));
  fs::copy_file(dir + "/TUM_depth.png", tmp.file("d.png"));
  tmp.write("rgb.txt", "1305031102.175304 c.png\n");
  tmp.write("depth.txt", "1305031102.160407 d.png\n");
  auto s = make_source("rgbd_tum", "path: " + tmp.str() + "\ngroundtruth: false\n");
  const auto samples = drain(*s.source);
  ASSERT_EQ(samples.size(), 1u);
  EXPECT_DOUBLE_EQ(samples[0].t, 1305031102.175304);
  const RgbdFrame* fr = samples[0].as<RgbdFrame>();
  ASSERT_NE(fr, nullptr);
  EXPECT_EQ(fr->depth.format, PixelFormat::kDepth16);
  const cv::Mat d = cv::imread(tmp.file("d.png"), cv::IMREAD_UNCHANGED);
  EXPECT_TRUE(same_bytes(fr->depth, d));
  // TUM depth is 5000 units per metre: most pixels read 0.3 .. 8 m.
  const uint16_t* p = reinterpret_cast<const uint16_t*>(fr->depth.data->data());
  size_t valid = 0;
  const size_t n = static_cast<size_t>(d.total());
  for (size_t i = 0; i < n; ++i) {
    const double m = p[i] * fr->depth.depth_unit_m;
    valid += m > 0.3 && m < 8;
  }
  EXPECT_GT(valid, n / 2);
}

std::vector<std::vector<std::string>> data_lines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::vector<std::string>> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ss(line);
    std::vector<std::string> f;
    for (std::string w; ss >> w;) f.push_back(w);
    out.push_back(f);
  }
  return out;
}

TEST(RgbdTum, ReadsBackWhatWispSimulateExports) {
  test::TempDir tmp;
  const std::string out = tmp.file("export");
  const auto r = test::run_wisp(
      "simulate config/sim_corridor.yaml --set sources.0.robot.max_duration_s=2 "
      "--set sources.0.camera.enabled=true --output " + test::shell_quote(out));
  ASSERT_EQ(r.exit_code, 0) << r.output;

  auto s = make_source("rgbd_tum", "path: " + out + "\ndepth_scale: 1000\ncamera: ros\n");
  const auto samples = drain(*s.source);
  test::expect_time_order(samples);
  const auto depth = data_lines(out + "/depth.txt");
  ASSERT_GT(depth.size(), 10u);
  std::map<std::string, std::vector<double>> gt;
  for (const auto& f : data_lines(out + "/groundtruth.txt")) {
    ASSERT_EQ(f.size(), 8u);
    std::vector<double> v;
    for (size_t i = 1; i < 8; ++i) v.push_back(std::stod(f[i]));
    gt[f[0]] = v;
  }
  size_t frames = 0, poses = 0;
  for (size_t i = 0; i < samples.size(); ++i) {
    char stamp[40];
    std::snprintf(stamp, sizeof stamp, "%.6f", samples[i].t);
    if (const auto* g = samples[i].as<GroundTruthSample>()) {
      ++poses;
      ASSERT_TRUE(gt.count(stamp)) << stamp;
      const auto& v = gt[stamp];
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(g->pose.t[k], v[k], 1e-9) << stamp;
      const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
      EXPECT_NEAR(std::abs(g->pose.q.dot(q.normalized())), 1.0, 1e-9) << stamp;
      ASSERT_LT(i + 1, samples.size());
      EXPECT_EQ(samples[i + 1].stream, "rgbd");
      EXPECT_EQ(samples[i + 1].t, samples[i].t);
      continue;
    }
    const RgbdFrame* fr = samples[i].as<RgbdFrame>();
    ASSERT_NE(fr, nullptr);
    ASSERT_LT(frames, depth.size());
    EXPECT_EQ(depth[frames][0], stamp);
    const cv::Mat d = cv::imread(out + "/" + depth[frames][1], cv::IMREAD_UNCHANGED);
    ASSERT_EQ(d.type(), CV_16UC1);
    EXPECT_TRUE(same_bytes(fr->depth, d)) << depth[frames][1];
    EXPECT_DOUBLE_EQ(fr->depth.depth_unit_m, 0.001);
    EXPECT_EQ(fr->color.width, 640);
    EXPECT_DOUBLE_EQ(fr->intrinsics.fx, 525);
    EXPECT_DOUBLE_EQ(fr->intrinsics.cx, 319.5);
    ++frames;
  }
  EXPECT_EQ(frames, depth.size());
  EXPECT_EQ(poses, frames);  // the simulator writes the ground truth at every frame time
}

}  // namespace
}  // namespace wisp
