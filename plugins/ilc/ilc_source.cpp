// Source of Indoor Location Competition 2.0 path files: one folder of walks on one floor. Each
// scan is yielded on `wifi`, preceded by the walker's interpolated position, on `survey_pose`
// for a mapping walk and on `groundtruth` for a test walk. The walks are laid end to end in
// time (mapping walks first) so one run maps and then tracks.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "ilc_options.hpp"
#include "odometry_emulation.hpp"
#include "path_file.hpp"
#include "walk_selection.hpp"
#include "wisp/error.hpp"
#include "wisp/limits.hpp"
#include "wisp/source.hpp"
#include "wisp/text_reader.hpp"

namespace wisp::ilc {
namespace fs = std::filesystem;
namespace {

// The sorted .txt file names of `folder`; a missing or empty folder is a DataError.
std::vector<std::string> list_walks(const std::string& folder) {
  std::error_code ec;
  if (!fs::is_directory(folder, ec))
    throw DataError(folder + ": expected a folder of ILC path files (*.txt), found " +
                    (fs::exists(folder, ec) ? "a file" : "nothing"));
  std::vector<std::string> files;
  for (const auto& e : fs::directory_iterator(folder))
    if (e.is_regular_file() && e.path().extension() == ".txt")
      files.push_back(e.path().filename().string());
  std::sort(files.begin(), files.end());
  if (files.empty()) throw DataError(folder + ": no path files (*.txt) in the folder");
  return files;
}

// Reads "width" and "height" of floor_info.json ({"map_info": {"height": H, "width": W}}).
bool read_floor_size(const std::string& path, double& width, double& height) {
  if (!std::filesystem::exists(path)) return false;
  std::string text;
  const std::string problem = read_input_file(path, &text);
  if (!problem.empty()) throw DataError(path + ": " + problem);
  auto number = [&](const char* key, double& out) {
    std::smatch m;
    const std::regex re(std::string("\"") + key + "\"\\s*:\\s*([-+0-9.eE]+)");
    if (!std::regex_search(text, m, re)) return false;
    out = std::stod(m[1].str());
    return true;
  };
  if (!number("width", width) || !number("height", height))
    throw DataError(path + ": expected {\"map_info\": {\"height\": H, \"width\": W}}");
  return true;
}

}  // namespace

class IlcSource : public PrecomputedSource {
 public:
  static Schema schema() { return ilc_schema(); }

  explicit IlcSource(const Config& config) : IlcSource(config, read_ilc_options(config)) {}

  IlcSource(const Config& config, const IlcOptions& o) {
    const std::string& folder = o.path;
    const std::string& prefix = o.stream_prefix;
    wifi_ = prefix + "wifi";
    survey_ = prefix + "survey_pose";
    gt_ = prefix + "groundtruth";
    odom_ = prefix + "odom";
    imu_ = prefix + "imu";
    waypoint_ = prefix + "waypoint";
    imu_walks_ = o.imu;
    waypoints_on_ = o.waypoint_stream;
    odom_on_ = o.odometry;
    odom_rate_ = o.odometry_rate_hz;
    // Its own random stream, derived from the instance seed (itself from run.seed).
    odometry_ = OdometryEmulator(o.odometry_noise, derive_seed(config.seed(), "odometry"));
    if (o.reference_map) read_reference_map(*o.reference_map);
    const std::vector<std::string> files = list_walks(folder);
    const WalkSelection sel = select_walks(config, o.walks, files);
    gap_s_ = o.walk_gap_s;
    metrics_["walks_available"] = static_cast<double>(files.size());
    for (size_t i : sel.map) add_walk(read(folder, files[i], o.path_file), i, false);
    for (size_t i : sel.test) add_walk(read(folder, files[i], o.path_file), i, true);
    metrics_["walks_map"] = static_cast<double>(sel.map.size());
    metrics_["walks_test"] = static_cast<double>(sel.test.size());
    read_floor_info(o.floor_info, folder);
    finish_metrics();
  }

  std::vector<StreamInfo> streams() const override {
    std::vector<StreamInfo> s{{survey_, payload_index_of<GroundTruthSample>(), 0},
                              {gt_, payload_index_of<GroundTruthSample>(), 0},
                              {wifi_, payload_index_of<WifiScan>(), 0}};
    if (odom_on_) s.push_back({odom_, payload_index_of<OdometrySample>(), odom_rate_});
    // Declared whenever it is asked for, so one config runs on floors with and without IMU
    // lines (a walk without them yields nothing on it; plugins/pdr says so).
    if (imu_walks_ != "none") s.push_back({imu_, payload_index_of<ImuSample>(), 0});
    if (waypoints_on_) s.push_back({waypoint_, payload_index_of<GroundTruthSample>(), 0});
    return s;
  }

  std::vector<LandmarkEstimate> groundtruth_landmarks() const override { return reference_; }

  Metrics metrics() const override { return metrics_; }

 private:
  // A sample and its place among the samples of the same time.
  struct Ranked {
    Sample sample;
    int rank;
  };
  static constexpr int kRankImu = 0, kRankPose = 1, kRankOdometry = 2, kRankScan = 3;

  PathFile read(const std::string& folder, const std::string& file,
                const PathFileOptions& options) {
    PathFile p = read_path_file((fs::path(folder) / file).string(), options, counts_);
    stale_ += p.stale_readings;
    empty_ += p.empty_scans;
    ignored_ += p.ignored_lines;
    return p;
  }

  // Appends one walk's samples, shifted to start walk_gap_s after the previous walk's end (the
  // walk starts at its first sample: a scan inside the waypoints' span, an IMU sample there).
  void add_walk(const PathFile& walk, size_t file_index, bool test) {
    const std::string key = "walk." + std::to_string(walks_);
    std::vector<Ranked> out;
    struct Posed {
      const RawScan* scan;
      double x, y;
    };
    std::vector<Posed> scans;
    for (const RawScan& s : walk.scans) {
      double x = 0, y = 0;
      if (interpolate_waypoints(walk.waypoints, s.t_ms, x, y))
        scans.push_back({&s, x, y});
      else
        ++outside_;
    }
    std::vector<const ImuRecord*> imu;
    const bool imu_on = imu_walks_ == "all" || (test && imu_walks_ == "test");
    if (imu_on && !walk.waypoints.empty())
      for (const ImuRecord& r : walk.imu)
        if (r.t_ms >= walk.waypoints.front().t_ms && r.t_ms <= walk.waypoints.back().t_ms)
          imu.push_back(&r);
    double last_scan_ms = 0;
    for (size_t k = 0; k < scans.size(); ++k) {
      const RawScan& s = *scans[k].scan;
      const double x = scans[k].x, y = scans[k].y, t = s.t_ms / 1000.0;
      // Odometry on the grid since the previous scan, then the scan's pose, the odometry at
      // the scan's time and the scan (a sensor sees the pose and the motion first).
      if (odom_on_ && k > 0)
        for (double tm = last_scan_ms + 1000.0 / odom_rate_; tm < double(s.t_ms) - 1e-3;
             tm += 1000.0 / odom_rate_)
          add_odometry(walk, tm, out);
      GroundTruthSample pose{Pose3(Eigen::Vector3d(x, y, 0), Eigen::Quaterniond::Identity())};
      out.push_back({{t, test ? gt_ : survey_, pose}, kRankPose});
      if (odom_on_) add_odometry(walk, double(s.t_ms), out);
      last_scan_ms = double(s.t_ms);
      out.push_back({{t, wifi_, s.scan}, kRankScan});
      readings_ += s.scan.readings.size();
    }
    for (const ImuRecord* r : imu) out.push_back({{r->t_ms / 1000.0, imu_, r->imu}, kRankImu});
    if (test && waypoints_on_)
      for (const Waypoint& w : walk.waypoints)
        out.push_back({{w.t_ms / 1000.0, waypoint_,
                        GroundTruthSample{Pose3(Eigen::Vector3d(w.x, w.y, 0),
                                                Eigen::Quaterniond::Identity())}},
                       kRankPose});
    // In time order; at one time the motion first, then the pose, then the scan.
    std::stable_sort(out.begin(), out.end(), [](const Ranked& a, const Ranked& b) {
      return a.sample.t < b.sample.t || (a.sample.t == b.sample.t && a.rank < b.rank);
    });
    double offset_s = 0;
    if (!out.empty()) {
      metrics_[key + ".start_unix_s"] = out.front().sample.t;
      offset_s = walks_ == 0 || !has_end_ ? 0.0 : end_s_ + gap_s_ - out.front().sample.t;
    }
    for (Ranked& r : out) {
      r.sample.t += offset_s;
      end_s_ = std::max(end_s_, r.sample.t);
      has_end_ = true;
      samples_.push_back(std::move(r.sample));
    }
    metrics_[key + ".file_index"] = static_cast<double>(file_index);
    metrics_[key + ".test"] = test ? 1.0 : 0.0;
    metrics_[key + ".scans"] = static_cast<double>(scans.size());
    metrics_[key + ".imu_samples"] = static_cast<double>(imu.size());
    metrics_[key + ".offset_s"] = offset_s;
    scans_ += scans.size();
    imu_samples_ += imu.size();
    if (walk.imu.empty()) ++walks_without_imu_;
    ++walks_;
  }

  // One emulated odometry sample at t_ms of `walk` (its original clock), shifted like the walk.
  // Between walks the first sample bridges the gap with one increment: the true displacement
  // from where the last walk ended, with the same noise, as if walked in a straight line.
  void add_odometry(const PathFile& walk, double t_ms, std::vector<Ranked>& out) {
    Pose2 truth;
    if (!waypoint_pose(walk.waypoints, t_ms, truth)) return;
    const Pose2& odom = odometry_.step(truth);
    out.push_back({{t_ms / 1000.0, odom_, OdometrySample{Pose3::from_pose2(odom)}},
                   kRankOdometry});
    ++odom_samples_;
  }

  // The reference AP map: an aps.csv with a header naming ap_id, x_m and y_m.
  void read_reference_map(const std::string& path) {
    TextReader in(path);
    std::string header_line;
    // '#' lines (provenance notes) before the header and between rows are skipped.
    do {
      if (!in.next(header_line))
        in.fail("empty reference map, expected a header ap_id,x_m,y_m,...");
    } while (trim(header_line).empty() || trim(header_line)[0] == '#');
    std::vector<std::string> header;
    for (std::string_view f : split_fields(header_line, ',')) header.emplace_back(trim(f));
    auto column = [&](const std::string& name) {
      const auto it = std::find(header.begin(), header.end(), name);
      if (it == header.end())
        in.fail("expected a header with a column '" + name +
                "' (wifi_rssi aps.csv: ap_id,x_m,y_m,...), found '" + header_line + "'");
      return static_cast<size_t>(it - header.begin());
    };
    const size_t id = column("ap_id"), x = column("x_m"), y = column("y_m");
    std::string line;
    while (in.next(line)) {
      if (trim(line).empty() || trim(line)[0] == '#') continue;
      const LineFields f(in, split_fields(line, ','));
      f.expect_at_least(std::max({id, x, y}) + 1, header_line);
      LandmarkEstimate l;
      l.id = std::string(trim(f.text(id, "ap_id")));
      l.position = Eigen::Vector3d(f.number(x, "x_m"), f.number(y, "y_m"), 0.0);
      reference_.push_back(l);
    }
    metrics_["reference_aps"] = static_cast<double>(reference_.size());
  }

  void read_floor_info(const std::optional<std::string>& floor_info, const std::string& folder) {
    const bool given = floor_info.has_value();
    const std::string path =
        given ? *floor_info : (fs::path(folder).parent_path() / "floor_info.json").string();
    if (given && !fs::exists(path)) throw DataError(path + ": cannot open floor_info file");
    double w = 0, h = 0;
    if (read_floor_size(path, w, h)) {
      metrics_["floor_width_m"] = w;
      metrics_["floor_height_m"] = h;
    }
  }

  void finish_metrics() {
    metrics_["walks"] = static_cast<double>(walks_);
    metrics_["scans"] = static_cast<double>(scans_);
    metrics_["readings"] = static_cast<double>(readings_);
    metrics_["dropped.readings_stale"] = static_cast<double>(stale_);
    metrics_["dropped.readings_rssi_out_of_range"] =
        static_cast<double>(counts_.rssi_out_of_range);
    metrics_["dropped.readings_duplicate_bssid"] = static_cast<double>(counts_.duplicate_bssid);
    metrics_["dropped.scans_outside_waypoints"] = static_cast<double>(outside_);
    metrics_["dropped.scans_empty"] = static_cast<double>(empty_);
    metrics_["ignored_lines"] = static_cast<double>(ignored_);
    metrics_["imu_samples"] = static_cast<double>(imu_samples_);
    metrics_["walks_without_imu"] = static_cast<double>(walks_without_imu_);
    if (odom_on_) {
      metrics_["odometry.samples"] = static_cast<double>(odom_samples_);
      metrics_["odometry.distance_m"] = odometry_.distance_m();
    }
    // Anomalies of the data itself (not choices of the config): non-zero is a warning.
    metrics_["warnings"] =
        static_cast<double>(counts_.rssi_out_of_range + counts_.duplicate_bssid);
  }

  std::string wifi_, survey_, gt_, odom_, imu_, waypoint_;
  std::string imu_walks_ = "all";
  bool waypoints_on_ = false;
  size_t imu_samples_ = 0, walks_without_imu_ = 0;
  double gap_s_ = 10;
  bool odom_on_ = false;
  double odom_rate_ = 2;
  OdometryEmulator odometry_{OdometryNoise{}, 0};
  size_t odom_samples_ = 0;
  std::vector<LandmarkEstimate> reference_;
  WifiScanCounts counts_;
  size_t walks_ = 0, scans_ = 0, readings_ = 0, stale_ = 0, empty_ = 0, ignored_ = 0,
         outside_ = 0;
  double end_s_ = 0;
  bool has_end_ = false;
  Metrics metrics_;
};

}  // namespace wisp::ilc

WISP_PLUGIN(wisp::ilc::IlcSource, wisp::PluginKind::kSource, "ilc", "0.1.0",
            "Indoor Location Competition 2.0 path files: WiFi scans and waypoint ground truth")
