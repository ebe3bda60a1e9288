// Source of the herolab robot logs: a robot in a 20 m × 26 m office hears one access point at
// (9, 0) on five antennas. Each row becomes a WiFi scan of five pseudo-APs
// ("herolab:ant1".."herolab:ant5", one per antenna), its ground-truth pose (survey_pose and/or
// groundtruth, by `role`) and an odometry sample integrated from the ground truth with
// optional noise.
#include <random>

#include "datalog.hpp"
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
  static Schema schema() {
    Schema s;
    s.require("file", ValueType::kPath, "",
              "A datalog, e.g. ../shared/data/wifi/herolab-robot/Dataset1.datalog.");
    s.add("role", ValueType::kEnum, "both", "",
          "Where the ground-truth pose of each scan goes: map (survey_pose), test "
          "(groundtruth) or both.")
        .one_of({"map", "test", "both"});
    s.add("rssi", ValueType::kEnum, "raw", "",
          "raw: the *_level_a columns (dBm). filtered: the *_level columns, a filtered signal "
          "level 0-100 (not dBm), mapped to dBm by filtered_scale_db and filtered_offset_dbm; "
          "level 0 is not heard.")
        .one_of({"raw", "filtered"});
    s.add("filtered_scale_db", ValueType::kDouble, "0.4225", "dB",
          "dBm per level step (default: least-squares fit of raw on filtered over Datasets 1-7).")
        .range(0, 10);
    s.add("filtered_offset_dbm", ValueType::kDouble, "-70.55", "dBm",
          "dBm of level 0 in the filtered mapping.")
        .range(-200, 0);
    s.add("antennas", ValueType::kIntList, "[1, 2, 3, 4, 5]", "",
          "Antennas to yield: 1 upper left, 2 upper right, 3 lower left, 4 lower right, "
          "5 centre.")
        .range(1, 5);
    s.add("odom.enabled", ValueType::kBool, "true", "", "Yield the `odom` stream.");
    s.add("odom.noise_trans", ValueType::kDouble, "0", "m/sqrt(m)",
          "Odometry distance error: standard deviation after 1 m driven (a random walk).")
        .range(0, 1);
    s.add("odom.noise_rot", ValueType::kDouble, "0", "rad/sqrt(rad)",
          "Odometry heading error: standard deviation after turning 1 rad (a random walk).")
        .range(0, 1);
    s.add("odom.noise_rot_per_m", ValueType::kDouble, "0", "rad/sqrt(m)",
          "Odometry heading error: standard deviation after 1 m driven (a random walk).")
        .range(0, 1);
    s.add("stream_prefix", ValueType::kString, "", "",
          "Prefix of the stream names (wifi, survey_pose, groundtruth, odom).");
    return s;
  }

  explicit HerolabSource(const Config& config) : rng_(config.seed()) {
    const std::string prefix = config.get_string("stream_prefix");
    wifi_ = prefix + "wifi";
    survey_ = prefix + "survey_pose";
    gt_ = prefix + "groundtruth";
    odom_ = prefix + "odom";
    antennas_ = config.get_ints("antennas");
    if (antennas_.empty()) config.fail("antennas", "expected at least one antenna (1..5)");
    const std::string role = config.get_string("role");
    map_ = role != "test";
    test_ = role != "map";
    filtered_ = config.get_string("rssi") == "filtered";
    scale_ = config.get_double("filtered_scale_db");
    offset_ = config.get_double("filtered_offset_dbm");
    odom_enabled_ = config.get_bool("odom.enabled");
    noise_trans_ = config.get_double("odom.noise_trans");
    noise_rot_ = config.get_double("odom.noise_rot");
    noise_rot_m_ = config.get_double("odom.noise_rot_per_m");
    build(read_datalog(config.get_path("file")));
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
  bool map_ = true, test_ = true, filtered_ = false, odom_enabled_ = true;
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
