// Source of one TUM RGB-D sequence folder (and of what `wisp simulate` exports, which uses the
// same layout with depth in millimetres): rgb.txt and depth.txt ("timestamp filename" lines,
// '#' comments), groundtruth.txt ("timestamp tx ty tz qx qy qz qw"). Colour and depth images
// are associated by nearest timestamp as TUM's associate.py does; the ground truth is
// interpolated at each frame's colour timestamp. Images are read lazily, one frame per next().
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <optional>

#include "tum_options.hpp"
#include "wisp/opencv_images.hpp"
#include "wisp/source.hpp"
#include "wisp/text_reader.hpp"

namespace wisp::tum {
namespace fs = std::filesystem;
namespace {

struct Entry {
  double t;
  std::string file;  ///< as written in the list, relative to the sequence folder
};

struct Stamped {
  double t;
  Pose3 pose;
};

bool comment_or_blank(std::string_view line) {
  const std::string_view s = trim(line);
  return s.empty() || s.front() == '#';
}

// rgb.txt / depth.txt: "timestamp filename" lines, sorted by time.
std::vector<Entry> read_list(const std::string& path) {
  TextReader in(path);
  std::vector<Entry> out;
  std::string line;
  while (in.next(line)) {
    if (comment_or_blank(line)) continue;
    LineFields f(in, split_whitespace(line));
    if (f.size() != 2)
      in.fail("expected 2 fields 'timestamp filename', found " + std::to_string(f.size()) +
              " field(s)");
    out.push_back({f.number(0, "timestamp"), std::string(f.text(1, "filename"))});
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Entry& a, const Entry& b) { return a.t < b.t; });
  return out;
}

// groundtruth.txt: "timestamp tx ty tz qx qy qz qw" lines, sorted by time.
std::vector<Stamped> read_groundtruth(const std::string& path) {
  TextReader in(path);
  std::vector<Stamped> out;
  std::string line;
  static const char* names[] = {"timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  while (in.next(line)) {
    if (comment_or_blank(line)) continue;
    LineFields f(in, split_whitespace(line));
    if (f.size() != 8)
      in.fail("expected 8 fields 'timestamp tx ty tz qx qy qz qw', found " +
              std::to_string(f.size()) + " field(s)");
    double v[8];
    for (size_t i = 0; i < 8; ++i) v[i] = f.number(i, names[i]);
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (!(q.norm() > 1e-9)) in.fail("expected a non-zero quaternion qx qy qz qw, found all zeros");
    out.push_back({v[0], Pose3(Eigen::Vector3d(v[1], v[2], v[3]), q)});
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const Stamped& a, const Stamped& b) { return a.t < b.t; });
  return out;
}

// TUM's associate.py: every (colour, depth) pair closer than max_dt is a candidate; the
// closest pairs are taken first, each image at most once; the result is in colour-time order.
std::vector<std::pair<size_t, size_t>> associate(const std::vector<Entry>& rgb,
                                                 const std::vector<Entry>& depth, double max_dt) {
  struct Candidate {
    double dt;
    size_t i, j;
  };
  std::vector<Candidate> c;
  for (size_t i = 0; i < rgb.size(); ++i) {
    auto lo = std::lower_bound(depth.begin(), depth.end(), rgb[i].t - max_dt,
                               [](const Entry& e, double t) { return e.t < t; });
    for (auto it = lo; it != depth.end() && it->t < rgb[i].t + max_dt; ++it) {
      const double dt = std::abs(rgb[i].t - it->t);
      if (dt < max_dt) c.push_back({dt, i, static_cast<size_t>(it - depth.begin())});
    }
  }
  std::stable_sort(c.begin(), c.end(),
                   [](const Candidate& a, const Candidate& b) { return a.dt < b.dt; });
  std::vector<bool> used_rgb(rgb.size()), used_depth(depth.size());
  std::vector<std::pair<size_t, size_t>> out;
  for (const Candidate& x : c) {
    if (used_rgb[x.i] || used_depth[x.j]) continue;
    used_rgb[x.i] = used_depth[x.j] = true;
    out.emplace_back(x.i, x.j);
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The pose at t (linear position, slerp orientation), or nullopt outside the samples' span.
std::optional<Pose3> interpolate(const std::vector<Stamped>& gt, double t) {
  if (gt.empty() || t < gt.front().t || t > gt.back().t) return std::nullopt;
  auto hi = std::upper_bound(gt.begin(), gt.end(), t,
                             [](double x, const Stamped& s) { return x < s.t; });
  if (hi == gt.end()) return gt.back().pose;
  const Stamped& b = *hi;
  const Stamped& a = *(hi - 1);  // a.t <= t < b.t
  const double u = (t - a.t) / (b.t - a.t);
  if (u == 0) return a.pose;
  return Pose3(a.pose.t + u * (b.pose.t - a.pose.t), a.pose.q.slerp(u, b.pose.q));
}

struct Preset {
  const char* name;
  double fx, fy, cx, cy;
};
// TUM's calibrated colour cameras (https://cvg.cit.tum.de/data/datasets/rgbd-dataset/file_formats)
// and the ROS default, which is also `wisp simulate`'s camera at 640x480.
constexpr Preset kPresets[] = {{"fr1", 517.3, 516.5, 318.6, 255.3},
                               {"fr2", 520.9, 521.0, 325.1, 249.7},
                               {"fr3", 535.4, 539.2, 320.1, 247.6},
                               {"ros", 525.0, 525.0, 319.5, 239.5}};

}  // namespace

class TumSource : public Source {
 public:
  static Schema schema() { return tum_schema(); }

  explicit TumSource(const Config& c) : TumSource(read_tum_options(c)) {}

  explicit TumSource(const TumOptions& o)
      : dir_(o.path),
        unit_m_(1.0 / o.depth_scale),
        rgb_(o.color_format == "rgb"),
        groundtruth_(o.groundtruth) {
    std::error_code ec;
    if (!fs::is_directory(dir_, ec))
      throw DataError(dir_ + ": expected a TUM RGB-D sequence folder, found " +
                       (fs::exists(dir_, ec) ? "a file" : "nothing"));
    for (const Preset& p : kPresets)
      if (o.camera == p.name) intr_.fx = p.fx, intr_.fy = p.fy, intr_.cx = p.cx, intr_.cy = p.cy;
    if (o.fx) intr_.fx = *o.fx;
    if (o.fy) intr_.fy = *o.fy;
    if (o.cx) intr_.cx = *o.cx;
    if (o.cy) intr_.cy = *o.cy;

    rgb_list_ = read_list(file("rgb.txt"));
    depth_list_ = read_list(file("depth.txt"));
    auto pairs = associate(rgb_list_, depth_list_, o.max_dt_s);
    const int64_t first = o.first;
    int64_t last = o.last;
    const int64_t n = static_cast<int64_t>(pairs.size());
    if (last < 0 || last >= n) last = n - 1;
    if (first > last)
      throw DataError(dir_ + ": no frames from index " + std::to_string(first) + " (" +
                       std::to_string(n) + " colour images have a depth image within max_dt_s " +
                       "of " + std::to_string(rgb_list_.size()) + " in rgb.txt)");
    pairs_.assign(pairs.begin() + first, pairs.begin() + last + 1);
    if (groundtruth_) {
      const auto gt = read_groundtruth(file("groundtruth.txt"));
      for (const auto& p : pairs_) poses_.push_back(interpolate(gt, rgb_list_[p.first].t));
    } else {
      poses_.assign(pairs_.size(), std::nullopt);
    }
    const double span = rgb_list_[pairs_.back().first].t - rgb_list_[pairs_.front().first].t;
    rate_hz_ = pairs_.size() > 1 && span > 0 ? (pairs_.size() - 1) / span : 30.0;
  }

  std::vector<StreamInfo> streams() const override {
    std::vector<StreamInfo> s{{"rgbd", payload_index_of<RgbdFrame>(), rate_hz_}};
    if (groundtruth_) s.push_back({"groundtruth", payload_index_of<GroundTruthSample>(), rate_hz_});
    return s;
  }

  std::optional<size_t> size_hint() const override {
    size_t n = pairs_.size();
    for (const auto& p : poses_) n += p.has_value();
    return n;
  }

  // A frame's ground truth (when there is one) comes first, then the frame, at the same time.
  std::optional<Sample> next() override {
    if (next_ >= pairs_.size()) return std::nullopt;
    const auto [i, j] = pairs_[next_];
    const double t = rgb_list_[i].t;
    if (poses_[next_] && !pose_done_) {
      pose_done_ = true;
      ++poses_yielded_;
      return Sample{t, "groundtruth", GroundTruthSample{*poses_[next_]}};
    }
    RgbdFrame f;
    f.color = opencv::read_color(file(rgb_list_[i].file), rgb_);
    f.depth = opencv::read_depth(file(depth_list_[j].file), unit_m_, f.color.width, f.color.height);
    f.intrinsics = intr_;
    f.intrinsics.width = f.color.width;
    f.intrinsics.height = f.color.height;
    ++next_;
    pose_done_ = false;
    return Sample{t, "rgbd", std::move(f)};
  }

  Metrics metrics() const override {
    return {{"frames", static_cast<double>(next_)},
            {"groundtruth", static_cast<double>(poses_yielded_)},
            {"rgb_listed", static_cast<double>(rgb_list_.size())},
            {"depth_listed", static_cast<double>(depth_list_.size())},
            {"fx", intr_.fx}, {"fy", intr_.fy}, {"cx", intr_.cx}, {"cy", intr_.cy}};
  }

 private:
  std::string file(const std::string& name) const { return (fs::path(dir_) / name).string(); }

  std::string dir_;
  double unit_m_;
  bool rgb_, groundtruth_;
  CameraIntrinsics intr_;
  std::vector<Entry> rgb_list_, depth_list_;
  std::vector<std::pair<size_t, size_t>> pairs_;
  std::vector<std::optional<Pose3>> poses_;
  double rate_hz_ = 30;
  size_t next_ = 0, poses_yielded_ = 0;
  bool pose_done_ = false;
};

}  // namespace wisp::tum

WISP_PLUGIN(wisp::tum::TumSource, wisp::PluginKind::kSource, "rgbd_tum", "0.1.0",
            "TUM RGB-D sequence folder (or a wisp simulate export) -> rgbd frames + ground truth")
