// Source of one Microsoft 7-Scenes sequence folder: frame-NNNNNN.color.jpg (8-bit colour),
// frame-NNNNNN.depth.png (16-bit, millimetres; 0 and 65535 mean no depth), frame-NNNNNN.pose.txt
// (4x4 camera-to-world) and camera-intrinsics.txt (3x3). The frames carry no timestamps: frame
// i is at i / rate_hz. Images are read lazily, one frame per next().
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <optional>
#include <regex>

#include "pose_file.hpp"
#include "sevenscenes_options.hpp"
#include "wisp/opencv_images.hpp"
#include "wisp/source.hpp"
#include "wisp/text_reader.hpp"

namespace wisp::sevenscenes {
namespace fs = std::filesystem;
namespace {

std::string frame_file(const std::string& dir, int64_t i, const char* suffix) {
  char name[64];
  std::snprintf(name, sizeof name, "frame-%06lld.%s", static_cast<long long>(i), suffix);
  return (fs::path(dir) / name).string();
}

// The highest N such that frame-N.color.jpg exists, counting up from `first`; -1 if none.
int64_t last_frame(const std::string& dir, int64_t first) {
  const std::regex re(R"(frame-(\d{6})\.color\.(jpg|png))");
  int64_t last = -1;
  for (const auto& e : fs::directory_iterator(dir)) {
    std::smatch m;
    const std::string name = e.path().filename().string();
    if (std::regex_match(name, m, re)) last = std::max<int64_t>(last, std::stoll(m[1].str()));
  }
  return last >= first ? last : -1;
}

}  // namespace

class SevenScenesSource : public Source {
 public:
  static Schema schema() { return sevenscenes_schema(); }

  explicit SevenScenesSource(const Config& c)
      : SevenScenesSource(c, read_sevenscenes_options(c)) {}

  SevenScenesSource(const Config& c, const SevenScenesOptions& o)
      : dir_(o.path),
        next_(o.first),
        rate_hz_(o.rate_hz),
        unit_m_(1.0 / o.depth_scale),
        rgb_(o.color_format == "rgb"),
        groundtruth_(o.groundtruth) {
    std::error_code ec;
    if (!fs::is_directory(dir_, ec))
      throw DataError(dir_ + ": expected a 7-Scenes sequence folder, found " +
                       (fs::exists(dir_, ec) ? "a file" : "nothing"));
    last_ = o.last;
    if (last_ >= 0 && last_ < next_)  // the config contradicts itself, whatever the data
      c.fail("last", "expected at least first (" + std::to_string(next_) + "), found " +
                         std::to_string(last_));
    if (last_ < 0) last_ = last_frame(dir_, next_);
    if (last_ < next_)
      throw DataError(dir_ + ": no frames from index " + std::to_string(next_) +
                       " (expected frame-NNNNNN.color.jpg files)");
    if (o.intrinsics) {
      const std::vector<double>& k = *o.intrinsics;
      if (k.size() != 4) c.fail("intrinsics", "expected [fx, fy, cx, cy], found " +
                                                  std::to_string(k.size()) + " numbers");
      intr_.fx = k[0], intr_.fy = k[1], intr_.cx = k[2], intr_.cy = k[3];
    } else {
      const Eigen::MatrixXd K = read_matrix((fs::path(dir_) / "camera-intrinsics.txt").string(), 3, 3);
      intr_.fx = K(0, 0), intr_.fy = K(1, 1), intr_.cx = K(0, 2), intr_.cy = K(1, 2);
      if (!(intr_.fx > 0 && intr_.fy > 0))
        throw DataError(dir_ + "/camera-intrinsics.txt: expected positive focal lengths");
    }
  }

  std::vector<StreamInfo> streams() const override {
    std::vector<StreamInfo> s{{"rgbd", payload_index_of<RgbdFrame>(), rate_hz_}};
    if (groundtruth_) s.push_back({"groundtruth", payload_index_of<GroundTruthSample>(), rate_hz_});
    return s;
  }

  std::optional<size_t> size_hint() const override {
    return static_cast<size_t>(last_ - first_ + 1) * (groundtruth_ ? 2 : 1);
  }

  // Each frame's ground truth comes first, then the frame, at the same time.
  std::optional<Sample> next() override {
    if (next_ > last_) return std::nullopt;
    const double t = static_cast<double>(next_) / rate_hz_;
    if (groundtruth_ && !pose_done_) {
      pose_done_ = true;
      return Sample{t, "groundtruth", GroundTruthSample{read_pose(frame_file(dir_, next_, "pose.txt"))}};
    }
    RgbdFrame f;
    std::string color = frame_file(dir_, next_, "color.jpg");
    if (!fs::exists(color)) {
      const std::string png = frame_file(dir_, next_, "color.png");
      if (fs::exists(png)) color = png;
    }
    f.color = opencv::read_color(color, rgb_);
    f.depth = opencv::read_depth(frame_file(dir_, next_, "depth.png"), unit_m_, f.color.width,
                         f.color.height);
    f.intrinsics = intr_;
    f.intrinsics.width = f.color.width;
    f.intrinsics.height = f.color.height;
    ++next_;
    ++frames_;
    pose_done_ = false;
    return Sample{t, "rgbd", std::move(f)};
  }

  Metrics metrics() const override {
    return {{"frames", static_cast<double>(frames_)}, {"fx", intr_.fx}, {"fy", intr_.fy},
            {"cx", intr_.cx}, {"cy", intr_.cy}};
  }

 private:
  std::string dir_;
  int64_t next_;
  int64_t first_ = next_;
  int64_t last_ = -1;
  double rate_hz_, unit_m_;
  bool rgb_, groundtruth_;
  CameraIntrinsics intr_;
  bool pose_done_ = false;
  size_t frames_ = 0;
};

}  // namespace wisp::sevenscenes

WISP_PLUGIN(wisp::sevenscenes::SevenScenesSource, wisp::PluginKind::kSource, "rgbd_7scenes",
            "0.1.0", "Microsoft 7-Scenes RGB-D sequence folder -> rgbd frames + ground truth")
