// Source of UJIIndoorLoc fingerprints: each CSV row is one WiFi scan at a synthetic time (row
// index × period_s), with its surveyed position on `survey_pose` (mapping rows) and/or
// `groundtruth` (evaluated rows). The floor is the height: z = FLOOR × floor_height_m.
#include <algorithm>
#include <map>

#include "uji_file.hpp"
#include "uji_options.hpp"
#include "wisp/source.hpp"

namespace wisp::uji {

class UjiSource : public PrecomputedSource {
 public:
  static Schema schema() { return uji_schema(); }

  explicit UjiSource(const Config& config) : UjiSource(config, read_uji_options(config)) {}

  UjiSource(const Config& config, const UjiOptions& o) {
    const std::string& prefix = o.stream_prefix;
    wifi_ = prefix + "wifi";
    survey_ = prefix + "survey_pose";
    gt_ = prefix + "groundtruth";
    period_s_ = o.period_s;
    floor_height_m_ = o.floor_height_m;
    if (o.origin.size() != 2) config.fail("origin", "expected [x0, y0], two numbers");
    origin_ = Eigen::Vector2d(o.origin[0], o.origin[1]);
    size_t first_row = add_file(read_uji_file(o.file, o.filter, counts_), 0, o.role != "test",
                                o.role != "map");
    if (o.test_file)
      add_file(read_uji_file(*o.test_file, o.filter, counts_), first_row, false, true);
    finish_metrics();
  }

  std::vector<StreamInfo> streams() const override {
    return {{survey_, payload_index_of<GroundTruthSample>(), 0},
            {gt_, payload_index_of<GroundTruthSample>(), 0},
            {wifi_, payload_index_of<WifiScan>(), 0}};
  }
  Metrics metrics() const override { return metrics_; }

 private:
  // Appends a file's rows; returns the row index after its last row.
  size_t add_file(UjiFile file, size_t first_row, bool map, bool test) {
    for (Fingerprint& fp : file.rows) {
      const double t = static_cast<double>(first_row + fp.row) * period_s_;
      const Eigen::Vector3d p(fp.x - origin_.x(), fp.y - origin_.y(), fp.floor * floor_height_m_);
      const GroundTruthSample pose{Pose3(p, Eigen::Quaterniond::Identity())};
      if (map) samples_.push_back({t, survey_, pose});
      if (test) samples_.push_back({t, gt_, pose});
      readings_ += fp.scan.readings.size();
      samples_.push_back({t, wifi_, std::move(fp.scan)});
      grow_bounds(fp);
    }
    scans_ += file.rows.size();
    rows_ += file.data_rows;
    filtered_ += file.filtered_rows;
    empty_ += file.empty_rows;
    aps_ = std::max(aps_, file.aps);
    return first_row + file.data_rows;
  }

  // Per-building bounding boxes in metrics, so an evaluation can tell the building from x, y.
  void grow_bounds(const Fingerprint& fp) {
    const std::string b = "building." + std::to_string(fp.building);
    const double x = fp.x - origin_.x(), y = fp.y - origin_.y();
    auto lo = [&](const std::string& k, double v) {
      auto [it, fresh] = metrics_.emplace(k, v);
      if (!fresh) it->second = std::min(it->second, v);
    };
    auto hi = [&](const std::string& k, double v) {
      auto [it, fresh] = metrics_.emplace(k, v);
      if (!fresh) it->second = std::max(it->second, v);
    };
    lo(b + ".x_min", x);
    hi(b + ".x_max", x);
    lo(b + ".y_min", y);
    hi(b + ".y_max", y);
    hi(b + ".floors", fp.floor + 1.0);
  }

  void finish_metrics() {
    metrics_["rows"] = static_cast<double>(rows_);
    metrics_["scans"] = static_cast<double>(scans_);
    metrics_["readings"] = static_cast<double>(readings_);
    metrics_["aps"] = static_cast<double>(aps_);
    metrics_["dropped.rows_filtered"] = static_cast<double>(filtered_);
    metrics_["dropped.scans_empty"] = static_cast<double>(empty_);
    metrics_["dropped.readings_rssi_out_of_range"] =
        static_cast<double>(counts_.rssi_out_of_range);
    metrics_["dropped.readings_duplicate_bssid"] = static_cast<double>(counts_.duplicate_bssid);
    metrics_["warnings"] =
        static_cast<double>(counts_.rssi_out_of_range + counts_.duplicate_bssid);
  }

  std::string wifi_, survey_, gt_;
  double period_s_ = 0, floor_height_m_ = 0;  // set from the options
  Eigen::Vector2d origin_ = Eigen::Vector2d::Zero();
  WifiScanCounts counts_;
  size_t rows_ = 0, scans_ = 0, readings_ = 0, filtered_ = 0, empty_ = 0, aps_ = 0;
  Metrics metrics_;
};

}  // namespace wisp::uji

WISP_PLUGIN(wisp::uji::UjiSource, wisp::PluginKind::kSource, "ujiindoorloc", "0.1.0",
            "UJIIndoorLoc CSV fingerprints: one WiFi scan a row, surveyed position and floor")
