#include "path_file.hpp"

#include <algorithm>
#include <cmath>

#include "wisp/error.hpp"
#include "wisp/text_reader.hpp"

namespace wisp::ilc {
namespace {

const char* const kWifiLayout = "t_ms, TYPE_WIFI, ssid, bssid, rssi_dbm, freq_mhz, last_seen_ms";
const char* const kWaypointLayout = "t_ms, TYPE_WAYPOINT, x_m, y_m";

enum class ImuType { kAccelerometer, kGyroscope, kRotationVector };
struct ImuLineType {
  const char* name;
  const char* layout;
};
const ImuLineType kImuLines[3] = {
    {"TYPE_ACCELEROMETER", "t_ms, TYPE_ACCELEROMETER, x_mps2, y_mps2, z_mps2, accuracy"},
    {"TYPE_GYROSCOPE", "t_ms, TYPE_GYROSCOPE, x_radps, y_radps, z_radps, accuracy"},
    {"TYPE_ROTATION_VECTOR", "t_ms, TYPE_ROTATION_VECTOR, x, y, z, accuracy"}};

// Each line type must be in time order on its own; the file interleaves them loosely
// (waypoints are often written a few seconds late), which is fine.
void check_order(const TextReader& reader, const char* type, int64_t t_ms, int64_t& last_ms) {
  if (t_ms < last_ms)
    reader.fail("column 1 (t_ms): time goes backwards: " + std::string(type) + " at " +
                std::to_string(t_ms) + " ms after one at " + std::to_string(last_ms) + " ms");
  last_ms = t_ms;
}

// A known line type has exactly its fields: an extra one means a shifted or merged line,
// whose numbers would otherwise be read from the wrong columns without a word.
void expect_fields(const LineFields& f, const TextReader& reader, size_t n, const char* layout) {
  f.expect_at_least(n, layout);
  if (f.size() > n)
    reader.fail("expected " + std::to_string(n) + " tab-separated fields (" + layout +
                "), found " + std::to_string(f.size()) + " (extra fields)");
}

class Parser {
 public:
  Parser(const std::string& path, const PathFileOptions& options, WifiScanCounts& counts)
      : reader_(path), options_(options), counts_(counts) {
    out_.path = path;
  }

  PathFile run() {
    std::string line;
    bool any = false;
    while (reader_.next(line)) {
      any = true;
      if (line.empty() || line[0] == '#') continue;
      const LineFields f(reader_, split_fields(line, '\t'));
      const std::string_view type = f.size() > 1 ? f.text(1, "type") : std::string_view();
      if (type == "TYPE_WIFI") {
        wifi(f);
      } else if (type == "TYPE_WAYPOINT") {
        waypoint(f);
      } else if (type == "TYPE_ACCELEROMETER") {
        imu(f, ImuType::kAccelerometer);
      } else if (type == "TYPE_GYROSCOPE") {
        imu(f, ImuType::kGyroscope);
      } else if (type == "TYPE_ROTATION_VECTOR") {
        imu(f, ImuType::kRotationVector);
      } else if (f.size() < 2 || !parse_int(f.text(0, "t_ms"))) {
        reader_.fail("expected '<t_ms>\\t<TYPE_...>\\t...', found '" + line.substr(0, 60) + "'");
      } else {
        ++out_.ignored_lines;
      }
    }
    if (!any) throw DataError(reader_.path() + ": empty file, expected an ILC path file");
    flush();
    merge_imu();
    return std::move(out_);
  }

 private:
  void wifi(const LineFields& f) {
    expect_fields(f, reader_, 7, kWifiLayout);
    const int64_t t_ms = f.integer(0, "t_ms");
    check_order(reader_, "TYPE_WIFI", t_ms, last_wifi_ms_);
    if (pending_has_lines_ && t_ms != pending_.t_ms) flush();
    pending_.t_ms = t_ms;
    pending_has_lines_ = true;
    WifiReading r;
    r.ssid = std::string(f.text(2, "ssid"));
    r.bssid = std::string(trim(f.text(3, "bssid")));
    if (r.bssid.empty()) f.fail(3, "bssid", "expected a BSSID, found an empty field");
    r.rssi_dbm = f.number(4, "rssi_dbm");
    r.frequency_mhz = f.number(5, "freq_mhz");
    const int64_t last_seen_ms = f.integer(6, "last_seen_ms");
    r.age_s = std::max<int64_t>(0, t_ms - last_seen_ms) / 1000.0;
    if (r.age_s > options_.max_age_s) {
      ++out_.stale_readings;
      return;
    }
    pending_.scan.readings.push_back(std::move(r));
  }

  void waypoint(const LineFields& f) {
    expect_fields(f, reader_, 4, kWaypointLayout);
    Waypoint w;
    w.t_ms = f.integer(0, "t_ms");
    check_order(reader_, "TYPE_WAYPOINT", w.t_ms, last_waypoint_ms_);
    w.x = f.number(2, "x_m");
    w.y = f.number(3, "y_m");
    out_.waypoints.push_back(w);
  }

  void imu(const LineFields& f, ImuType type) {
    const ImuLineType& line = kImuLines[static_cast<int>(type)];
    expect_fields(f, reader_, 6, line.layout);
    ImuRecord r;
    r.t_ms = f.integer(0, "t_ms");
    check_order(reader_, line.name, r.t_ms, last_imu_ms_[static_cast<int>(type)]);
    const Eigen::Vector3d v(f.number(2, "x"), f.number(3, "y"), f.number(4, "z"));
    // Android's SENSOR_STATUS_* values: -1 (no contact) to 3 (high).
    const int64_t accuracy = f.integer(5, "accuracy");
    if (accuracy < -1 || accuracy > 3)
      f.fail(5, "accuracy", "expected an Android sensor accuracy from -1 to 3, found " +
                                std::to_string(accuracy));
    switch (type) {
      case ImuType::kAccelerometer: r.imu.accelerometer = v; break;
      case ImuType::kGyroscope: r.imu.gyroscope = v; break;
      case ImuType::kRotationVector: {
        // Android writes the vector part of a unit quaternion with w >= 0.
        const double n2 = v.squaredNorm();
        if (n2 > 1.0 + 1e-3)
          f.fail(2, "x", "expected the vector part of a unit quaternion (|(x, y, z)| <= 1), "
                 "found |(x, y, z)| = " + std::to_string(std::sqrt(n2)));
        const double w = std::sqrt(std::max(0.0, 1.0 - n2));
        r.imu.orientation = Eigen::Quaterniond(w, v.x(), v.y(), v.z()).normalized();
        r.imu.orientation_accuracy = static_cast<int>(accuracy);
        break;
      }
    }
    out_.imu.push_back(std::move(r));
  }

  // The three IMU types are each in time order, but may interleave loosely: sorts the records
  // by time and merges the parts that share one.
  void merge_imu() {
    std::vector<ImuRecord>& v = out_.imu;
    std::stable_sort(v.begin(), v.end(),
                     [](const ImuRecord& a, const ImuRecord& b) { return a.t_ms < b.t_ms; });
    size_t kept = 0;
    for (size_t i = 0; i < v.size(); ++i) {
      if (kept > 0 && v[kept - 1].t_ms == v[i].t_ms && merges(v[kept - 1].imu, v[i].imu)) continue;
      if (kept != i) v[kept] = std::move(v[i]);
      ++kept;
    }
    v.resize(kept);
  }

  // Adds the parts of `from` to `into` when none is already there.
  static bool merges(ImuSample& into, const ImuSample& from) {
    if ((from.accelerometer && into.accelerometer) || (from.gyroscope && into.gyroscope) ||
        (from.orientation && into.orientation))
      return false;
    if (from.accelerometer) into.accelerometer = from.accelerometer;
    if (from.gyroscope) into.gyroscope = from.gyroscope;
    if (from.orientation) {
      into.orientation = from.orientation;
      into.orientation_accuracy = from.orientation_accuracy;
    }
    return true;
  }

  // Ends the scan being collected: checks it and keeps it when anything is left.
  void flush() {
    if (pending_has_lines_) {
      check_wifi_scan(pending_.scan, counts_);
      if (pending_.scan.readings.empty())
        ++out_.empty_scans;
      else
        out_.scans.push_back(std::move(pending_));
    }
    pending_ = RawScan{};
    pending_has_lines_ = false;
  }

  TextReader reader_;
  PathFileOptions options_;
  WifiScanCounts& counts_;
  PathFile out_;
  RawScan pending_;
  bool pending_has_lines_ = false;
  int64_t last_wifi_ms_ = INT64_MIN, last_waypoint_ms_ = INT64_MIN;
  int64_t last_imu_ms_[3] = {INT64_MIN, INT64_MIN, INT64_MIN};
};

}  // namespace

PathFile read_path_file(const std::string& path, const PathFileOptions& options,
                        WifiScanCounts& counts) {
  return Parser(path, options, counts).run();
}

bool interpolate_waypoints(const std::vector<Waypoint>& w, int64_t t_ms, double& x, double& y) {
  if (w.empty() || t_ms < w.front().t_ms || t_ms > w.back().t_ms) return false;
  auto hi = std::lower_bound(w.begin(), w.end(), t_ms,
                             [](const Waypoint& p, int64_t t) { return p.t_ms < t; });
  if (hi->t_ms == t_ms || hi == w.begin()) {
    x = hi->x;
    y = hi->y;
    return true;
  }
  const Waypoint& a = *(hi - 1);
  const Waypoint& b = *hi;
  const double u = double(t_ms - a.t_ms) / double(b.t_ms - a.t_ms);
  x = a.x + u * (b.x - a.x);
  y = a.y + u * (b.y - a.y);
  return true;
}

}  // namespace wisp::ilc
