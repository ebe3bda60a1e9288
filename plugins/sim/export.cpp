#include "export.hpp"

#include <cstdio>
#include <filesystem>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "wisp/error.hpp"
#include "world_svg.hpp"

namespace wisp::sim {
namespace {

namespace fs = std::filesystem;

std::string f6(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.6f", v);
  return buf;
}

std::string pose_text(const Pose3& p) {
  char buf[160];
  std::snprintf(buf, sizeof buf, "%.6f %.6f %.6f %.8f %.8f %.8f %.8f", p.t.x(), p.t.y(), p.t.z(),
                p.q.x(), p.q.y(), p.q.z(), p.q.w());
  return buf;
}

std::ofstream open(const fs::path& path, const std::string& header) {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw Error(path.string() + ": cannot write", kExitFailure);
  out << header;
  return out;
}

}  // namespace

struct Exporter::Files {
  fs::path dir;
  std::ofstream rgb_txt, depth_txt, gt_txt, odom_csv, wifi_csv, range_csv;
  std::vector<size_t> sheet_frames;
  std::vector<cv::Mat> thumbs;
  std::vector<double> thumb_times;
};

Exporter::Exporter(const ExportOptions& options, const World& world,
                   const std::vector<Pose2>& truth, const std::vector<Eigen::Vector2d>& beacons,
                   size_t frame_count)
    : options_(options), files_(std::make_unique<Files>()), frame_count_(frame_count) {
  Files& f = *files_;
  f.dir = options.dir;
  std::error_code ec;
  fs::create_directories(f.dir / "rgb", ec);
  fs::create_directories(f.dir / "depth", ec);
  if (ec) throw Error(options.dir + ": cannot create the export folder: " + ec.message(), kExitFailure);
  f.rgb_txt = open(f.dir / "rgb.txt", "# color images (wisp sim)\n# timestamp filename\n");
  f.depth_txt = open(f.dir / "depth.txt",
                     "# depth images (wisp sim): 16-bit PNG, millimetres (factor 1000), 0 = no "
                     "reading\n# timestamp filename\n");
  f.gt_txt = open(f.dir / "groundtruth.txt",
                  "# ground-truth trajectory (wisp sim), body to world\n"
                  "# timestamp tx ty tz qx qy qz qw\n");
  f.odom_csv = open(f.dir / "odometry.csv", "t,x,y,z,qx,qy,qz,qw\n");
  f.wifi_csv = open(f.dir / "wifi.csv", "t,bssid,ssid,rssi_dbm,frequency_mhz,age_s\n");
  f.range_csv = open(f.dir / "range.csv", "t,target,range_m\n");
  {
    std::ofstream aps = open(f.dir / "aps.csv", "bssid,ssid,x,y,z,p0_dbm,eta,frequency_mhz\n");
    for (const AccessPoint& ap : world.aps)
      aps << ap.bssid << "," << ap.ssid << "," << f6(ap.position.x()) << "," << f6(ap.position.y())
          << "," << f6(ap.position.z()) << "," << f6(ap.p0_dbm) << "," << f6(ap.eta) << ","
          << f6(ap.frequency_mhz) << "\n";
  }
  open(f.dir / "world.yaml", "# the simulated world, as `world.file` reads it\n") << world.yaml;
  open(f.dir / "world.svg", "") << world_svg(world, truth, beacons);
  const size_t k = std::min<size_t>(options.contact_frames, frame_count);
  for (size_t i = 0; i < k; ++i)
    f.sheet_frames.push_back(k == 1 ? 0 : i * (frame_count - 1) / (k - 1));
}

Exporter::~Exporter() = default;

void Exporter::write(const Sample& s) {
  Files& f = *files_;
  const std::string t = f6(s.t);
  if (const auto* o = s.as<OdometrySample>()) {
    std::string line = pose_text(o->pose);
    for (char& c : line) c = c == ' ' ? ',' : c;
    f.odom_csv << t << "," << line << "\n";
  } else if (const auto* g = s.as<GroundTruthSample>()) {
    f.gt_txt << t << " " << pose_text(g->pose) << "\n";
  } else if (const auto* w = s.as<WifiScan>()) {
    for (const WifiReading& r : w->readings)
      f.wifi_csv << t << "," << r.bssid << "," << r.ssid << "," << r.rssi_dbm << ","
                 << r.frequency_mhz << "," << f6(r.age_s) << "\n";
  } else if (const auto* r = s.as<RangeScan>()) {
    for (const RangeReading& x : r->readings)
      f.range_csv << t << "," << x.target_id << "," << f6(x.range_m) << "\n";
  } else if (const auto* frame = s.as<RgbdFrame>()) {
    const Image& c = frame->color;
    const Image& d = frame->depth;
    cv::Mat color(c.height, c.width, CV_8UC3, const_cast<uint8_t*>(c.data->data()));
    cv::Mat bgr;
    if (c.format == PixelFormat::kRgb8)
      cv::cvtColor(color, bgr, cv::COLOR_RGB2BGR);
    else
      bgr = color;
    cv::Mat depth(d.height, d.width, CV_16UC1, const_cast<uint8_t*>(d.data->data()));
    const std::vector<int> png{cv::IMWRITE_PNG_COMPRESSION, options_.png_compression};
    const std::string name = t + ".png";
    if (!cv::imwrite((f.dir / "rgb" / name).string(), bgr, png) ||
        !cv::imwrite((f.dir / "depth" / name).string(), depth, png))
      throw Error(options_.dir + ": cannot write frame " + name, kExitFailure);
    f.rgb_txt << t << " rgb/" << name << "\n";
    f.depth_txt << t << " depth/" << name << "\n";
    for (size_t pick : f.sheet_frames) {
      if (pick != frame_index_) continue;
      cv::Mat small_c, small_d, d8, d_color, cell;
      cv::resize(bgr, small_c, cv::Size(240, 180), 0, 0, cv::INTER_AREA);
      // Near is bright; holes stay black.
      depth.convertTo(d8, CV_8U, -255.0 / 8000.0, 255.0);
      d8.setTo(0, depth == 0);
      cv::resize(d8, small_d, cv::Size(240, 180), 0, 0, cv::INTER_NEAREST);
      cv::cvtColor(small_d, d_color, cv::COLOR_GRAY2BGR);
      cv::vconcat(small_c, d_color, cell);
      cv::putText(cell, "t=" + f6(s.t).substr(0, f6(s.t).size() - 4) + " s", {6, 18},
                  cv::FONT_HERSHEY_SIMPLEX, 0.5, {0, 255, 255}, 1);
      f.thumbs.push_back(cell);
      break;
    }
    ++frame_index_;
  }
}

void Exporter::finish() {
  if (finished_) return;
  finished_ = true;
  Files& f = *files_;
  for (std::ofstream* s : {&f.rgb_txt, &f.depth_txt, &f.gt_txt, &f.odom_csv, &f.wifi_csv,
                           &f.range_csv})
    s->close();
  if (f.thumbs.empty()) return;
  const int cols = 4;
  std::vector<cv::Mat> rows;
  for (size_t i = 0; i < f.thumbs.size(); i += cols) {
    std::vector<cv::Mat> row(f.thumbs.begin() + i,
                             f.thumbs.begin() + std::min(f.thumbs.size(), i + cols));
    while (row.size() < static_cast<size_t>(cols))
      row.push_back(cv::Mat::zeros(f.thumbs[0].size(), f.thumbs[0].type()));
    cv::Mat r;
    cv::hconcat(row, r);
    rows.push_back(r);
  }
  cv::Mat sheet;
  cv::vconcat(rows, sheet);
  cv::imwrite((f.dir / "contact_sheet.png").string(), sheet);
}

}  // namespace wisp::sim
