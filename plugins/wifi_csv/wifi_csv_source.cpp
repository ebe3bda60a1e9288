// Source of plain WiFi logs, a format for anyone's own recordings: a CSV of readings
// (t,bssid,rssi_dbm,freq_mhz[,ssid][,age_s]) and, optionally, a TUM ground-truth trajectory
// that is interpolated at each scan time.
#include "csv_log.hpp"
#include "wifi_csv_options.hpp"
#include "wisp/source.hpp"

namespace wisp::wifi_csv {

class WifiCsvSource : public PrecomputedSource {
 public:
  static Schema schema() { return wifi_csv_schema(); }

  explicit WifiCsvSource(const Config& config) : WifiCsvSource(read_wifi_csv_options(config)) {}

  explicit WifiCsvSource(const WifiCsvOptions& o) {
    const std::string& prefix = o.stream_prefix;
    wifi_ = prefix + "wifi";
    survey_ = prefix + "survey_pose";
    gt_ = prefix + "groundtruth";
    const bool map = o.role != "test", test = o.role != "map";
    std::vector<TimedScan> scans = read_wifi_csv(o.path, counts_, empty_);
    const bool has_truth = o.groundtruth.has_value();
    const Trajectory truth = has_truth ? read_tum(*o.groundtruth) : Trajectory{};
    for (TimedScan& s : scans) {
      if (has_truth) {
        Pose3 pose;
        if (!interpolate_pose(truth, s.t, pose)) {
          ++outside_;
          continue;
        }
        if (map) samples_.push_back({s.t, survey_, GroundTruthSample{pose}});
        if (test) samples_.push_back({s.t, gt_, GroundTruthSample{pose}});
      }
      readings_ += s.scan.readings.size();
      samples_.push_back({s.t, wifi_, std::move(s.scan)});
      ++scans_;
    }
  }

  std::vector<StreamInfo> streams() const override {
    return {{survey_, payload_index_of<GroundTruthSample>(), 0},
            {gt_, payload_index_of<GroundTruthSample>(), 0},
            {wifi_, payload_index_of<WifiScan>(), 0}};
  }
  Metrics metrics() const override {
    return {{"scans", double(scans_)},
            {"readings", double(readings_)},
            {"dropped.scans_empty", double(empty_)},
            {"dropped.scans_outside_groundtruth", double(outside_)},
            {"dropped.readings_rssi_out_of_range", double(counts_.rssi_out_of_range)},
            {"dropped.readings_duplicate_bssid", double(counts_.duplicate_bssid)},
            {"warnings", double(counts_.rssi_out_of_range + counts_.duplicate_bssid)}};
  }

 private:
  std::string wifi_, survey_, gt_;
  WifiScanCounts counts_;
  size_t scans_ = 0, readings_ = 0, empty_ = 0, outside_ = 0;
};

}  // namespace wisp::wifi_csv

WISP_PLUGIN(wisp::wifi_csv::WifiCsvSource, wisp::PluginKind::kSource, "wifi_csv", "0.1.0",
            "Plain CSV WiFi logs (t,bssid,rssi_dbm,freq_mhz) with an optional TUM ground truth")
