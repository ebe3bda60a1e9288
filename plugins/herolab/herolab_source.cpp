// Source of the herolab robot logs: a robot in a 20 m × 26 m office hears one access point at
// (9, 0) on five antennas. Each row becomes a WiFi scan of five pseudo-APs
// ("herolab:ant1".."herolab:ant5", one per antenna), its ground-truth pose (survey_pose and/or
// groundtruth, by `role`) and an odometry sample integrated from the ground truth with
// optional noise.
#include <random>

#include "datalog.hpp"
#include "herolab_options.hpp"
#include "wisp/source.hpp"
#include "wisp/wifi_scan_checks.hpp"

namespace wisp::herolab {
namespace {

// Where the access point is, in the frame of the logs (the robot starts at the origin).
const Eigen::Vector3d kAccessPoint(9.0, 0.0, 0.0);

std::string antenna_id(int64_t antenna) { return "herolab:ant" + std::to_string(antenna); }

}  // namespace

class HerolabSource : public PrecomputedSource {
 public:
  static Schema schema() { return herolab_schema(); }

  explicit HerolabSource(const Config& config)
      : HerolabSource(config, read_herolab_options(config)) {}

  HerolabSource(const Config& config, const HerolabOptions& o) : rng_(config.seed()) {
    const std::string& prefix = o.stream_prefix;
    wifi_ = prefix + "wifi";
    survey_ = prefix + "survey_pose";
    gt_ = prefix + "groundtruth";
    odom_ = prefix + "odom";
    antennas_ = o.antennas;
    if (antennas_.empty()) config.fail("antennas", "expected at least one antenna (1..5)");
    map_ = o.role != "test";
    test_ = o.role != "map";
    filtered_ = o.rssi == "filtered";
    scale_ = o.filtered_scale_db;
    offset_ = o.filtered_offset_dbm;
    odom_enabled_ = o.odom;
    noise_trans_ = o.odom_noise_trans;
    noise_rot_ = o.odom_noise_rot;
    noise_rot_m_ = o.odom_noise_rot_per_m;
    build(read_datalog(o.file));
  }

  std::vector<StreamInfo> streams() const override {
    std::vector<StreamInfo> s{{survey_, payload_index_of<GroundTruthSample>(), 0},
                              {gt_, payload_index_of<GroundTruthSample>(), 0},
                              {wifi_, payload_index_of<WifiScan>(), 0}};
    if (odom_enabled_) s.push_back({odom_, payload_index_of<OdometrySample>(), 0});
    return s;
  }

  /// The one access point, once per antenna id yielded, at (9, 0, 0).
  std::vector<LandmarkEstimate> groundtruth_landmarks() const override {
    std::vector<LandmarkEstimate> out;
    for (int64_t a : antennas_) {
      LandmarkEstimate l;
      l.id = antenna_id(a);
      l.position = kAccessPoint;
      out.push_back(l);
    }
    return out;
  }

  Metrics metrics() const override {
    return {{"rows", double(rows_)},
            {"scans", double(scans_)},
            {"readings", double(counts_.readings)},
            {"duration_s", duration_s_},
            {"path_length_m", path_length_m_},
            {"dropped.scans_empty", double(empty_)},
            {"dropped.readings_not_heard", double(not_heard_)},
            {"dropped.readings_rssi_out_of_range", double(counts_.rssi_out_of_range)},
            {"dropped.readings_duplicate_bssid", double(counts_.duplicate_bssid)},
            {"warnings", double(counts_.rssi_out_of_range + counts_.duplicate_bssid)}};
  }

 private:
  void build(const std::vector<DatalogRow>& rows) {
    rows_ = rows.size();
    if (!rows.empty()) duration_s_ = rows.back().t - rows.front().t;
    Pose2 odom;
    for (size_t i = 0; i < rows.size(); ++i) {
      const DatalogRow& r = rows[i];
      if (odom_enabled_) odom = integrate_odometry(rows, i, odom);
      WifiScan scan = make_scan(r);
      // Same time: the pose first, then odometry, then the scan (a sensor sees the pose first).
      if (!scan.readings.empty()) {
        if (map_) samples_.push_back({r.t, survey_, GroundTruthSample{r.pose}});
        if (test_) samples_.push_back({r.t, gt_, GroundTruthSample{r.pose}});
      }
      if (odom_enabled_) samples_.push_back({r.t, odom_, OdometrySample{Pose3::from_pose2(odom)}});
      if (scan.readings.empty()) {
        ++empty_;
        continue;
      }
      samples_.push_back({r.t, wifi_, std::move(scan)});
      ++scans_;
    }
  }

  WifiScan make_scan(const DatalogRow& r) {
    WifiScan scan;
    for (int64_t a : antennas_) {
      const size_t k = static_cast<size_t>(a - 1);
      WifiReading reading;
      reading.bssid = antenna_id(a);
      if (filtered_) {
        if (r.filtered[k] <= 0) {
          ++not_heard_;
          continue;
        }
        reading.rssi_dbm = offset_ + scale_ * r.filtered[k];
      } else {
        reading.rssi_dbm = r.raw[k];
      }
      scan.readings.push_back(reading);
    }
    check_wifi_scan(scan, counts_);
    return scan;
  }

  // The odometry frame starts at the first true pose; each true increment is corrupted and
  // integrated, so the odometry drifts like a wheel encoder's (noise 0: it is the truth).
  Pose2 integrate_odometry(const std::vector<DatalogRow>& rows, size_t i, const Pose2& odom) {
    if (i == 0) return rows[0].pose.to_pose2();
    const Pose2 inc = rows[i - 1].pose.to_pose2().between(rows[i].pose.to_pose2());
    const double ds = std::hypot(inc.x, inc.y);
    path_length_m_ += ds;
    const double s_noise = noise_trans_ * std::sqrt(ds);
    const double r_noise =
        std::sqrt(noise_rot_ * noise_rot_ * std::abs(inc.theta) + noise_rot_m_ * noise_rot_m_ * ds);
    const double scale = ds > 0 ? 1.0 + s_noise / ds * gauss_(rng_) : 1.0;
    const double dtheta = r_noise * gauss_(rng_);
    return odom.compose(Pose2(inc.x * scale, inc.y * scale, inc.theta + dtheta));
  }

  std::string wifi_, survey_, gt_, odom_;
  std::vector<int64_t> antennas_;
  // Set from the options in the constructor.
  bool map_ = false, test_ = false, filtered_ = false, odom_enabled_ = false;
  double scale_ = 0, offset_ = 0, noise_trans_ = 0, noise_rot_ = 0, noise_rot_m_ = 0;
  std::mt19937_64 rng_;
  std::normal_distribution<double> gauss_{0.0, 1.0};
  WifiScanCounts counts_;
  size_t rows_ = 0, scans_ = 0, empty_ = 0, not_heard_ = 0;
  double duration_s_ = 0, path_length_m_ = 0;
};

}  // namespace wisp::herolab

WISP_PLUGIN(wisp::herolab::HerolabSource, wisp::PluginKind::kSource, "herolab", "0.1.0",
            "herolab robot logs: one AP at (9, 0) heard on 5 antennas, ground truth, odometry")
