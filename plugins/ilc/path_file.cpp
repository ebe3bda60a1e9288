#include "path_file.hpp"

#include <algorithm>

#include "wisp/error.hpp"
#include "wisp/text_reader.hpp"

namespace wisp::ilc {
namespace {

const char* const kWifiLayout = "t_ms, TYPE_WIFI, ssid, bssid, rssi_dbm, freq_mhz, last_seen_ms";
const char* const kWaypointLayout = "t_ms, TYPE_WAYPOINT, x_m, y_m";

// Each line type must be in time order on its own; the file interleaves them loosely
// (waypoints are often written a few seconds late), which is fine.
void check_order(const TextReader& reader, const char* type, int64_t t_ms, int64_t& last_ms) {
  if (t_ms < last_ms)
    reader.fail("column 1 (t_ms): time goes backwards: " + std::string(type) + " at " +
                std::to_string(t_ms) + " ms after one at " + std::to_string(last_ms) + " ms");
  last_ms = t_ms;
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
      } else if (f.size() < 2 || !parse_int(f.text(0, "t_ms"))) {
        reader_.fail("expected '<t_ms>\\t<TYPE_...>\\t...', found '" + line.substr(0, 60) + "'");
      } else {
        ++out_.ignored_lines;
      }
    }
    if (!any) throw DataError(reader_.path() + ": empty file, expected an ILC path file");
    flush();
    return std::move(out_);
  }

 private:
  void wifi(const LineFields& f) {
    f.expect_at_least(7, kWifiLayout);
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
    f.expect_at_least(4, kWaypointLayout);
    Waypoint w;
    w.t_ms = f.integer(0, "t_ms");
    check_order(reader_, "TYPE_WAYPOINT", w.t_ms, last_waypoint_ms_);
    w.x = f.number(2, "x_m");
    w.y = f.number(3, "y_m");
    out_.waypoints.push_back(w);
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
