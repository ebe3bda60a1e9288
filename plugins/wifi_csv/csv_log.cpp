#include "csv_log.hpp"

#include <algorithm>
#include <map>

#include "wisp/error.hpp"
#include "wisp/text_reader.hpp"

namespace wisp::wifi_csv {
namespace {

const std::vector<std::string> kKnownColumns = {"t", "bssid", "rssi_dbm", "freq_mhz", "ssid",
                                                "age_s"};

// Column positions by name; -1 when the optional column is absent.
struct Columns {
  size_t count = 0;
  std::map<std::string, int> at;
  int operator[](const std::string& name) const { return at.count(name) ? at.at(name) : -1; }
};

Columns read_header(TextReader& reader, std::string& line) {
  bool found = false;
  while (reader.next(line))
    if (!trim(line).empty() && line[0] != '#') {
      found = true;
      break;
    }
  if (!found)
    throw DataError(reader.path() + ": empty file, expected the header line "
                                    "'t,bssid,rssi_dbm,freq_mhz'");
  Columns c;
  const auto names = split_fields(line, ',');
  c.count = names.size();
  for (size_t i = 0; i < names.size(); ++i) {
    std::string name(trim(names[i]));
    // `wisp simulate` writes its wifi.csv with frequency_mhz: the same column.
    if (name == "frequency_mhz") name = "freq_mhz";
    if (std::find(kKnownColumns.begin(), kKnownColumns.end(), name) == kKnownColumns.end())
      reader.fail("header column " + std::to_string(i + 1) + ": expected one of t, bssid, "
                  "rssi_dbm, freq_mhz, ssid, age_s, found '" + name + "'");
    if (c.at.count(name)) reader.fail("header: column '" + name + "' appears twice");
    c.at[name] = static_cast<int>(i);
  }
  for (const char* required : {"t", "bssid", "rssi_dbm"})
    if (c[required] < 0)
      reader.fail(std::string("header: expected a column named ") + required +
                  " (the header is t,bssid,rssi_dbm,freq_mhz[,ssid][,age_s]), found '" + line +
                  "'");
  return c;
}

WifiReading parse_reading(const LineFields& f, const Columns& c) {
  WifiReading r;
  r.bssid = std::string(trim(f.text(c["bssid"], "bssid")));
  if (r.bssid.empty()) f.fail(c["bssid"], "bssid", "expected a BSSID, found an empty field");
  r.rssi_dbm = f.number(c["rssi_dbm"], "rssi_dbm");
  if (c["freq_mhz"] >= 0) r.frequency_mhz = f.number(c["freq_mhz"], "freq_mhz");
  if (c["ssid"] >= 0) r.ssid = std::string(f.text(c["ssid"], "ssid"));
  if (c["age_s"] >= 0) r.age_s = f.number(c["age_s"], "age_s");
  return r;
}

}  // namespace

std::vector<TimedScan> read_wifi_csv(const std::string& path, WifiScanCounts& counts,
                                     size_t& empty_scans) {
  TextReader reader(path);
  std::string line;
  const Columns c = read_header(reader, line);
  std::vector<TimedScan> out;
  TimedScan pending;
  bool has_pending = false;
  auto flush = [&] {
    if (!has_pending) return;
    check_wifi_scan(pending.scan, counts);
    if (pending.scan.readings.empty())
      ++empty_scans;
    else
      out.push_back(std::move(pending));
    pending = TimedScan{};
    has_pending = false;
  };
  while (reader.next(line)) {
    if (trim(line).empty() || line[0] == '#') continue;
    const LineFields f(reader, split_fields(line, ','));
    if (f.size() != c.count)
      reader.fail("expected " + std::to_string(c.count) + " comma-separated fields as in the "
                  "header, found " + std::to_string(f.size()));
    const double t = f.number(c["t"], "t");
    if (has_pending && t < pending.t)
      f.fail(c["t"], "t", "time goes backwards: " + std::string(f.text(c["t"], "t")) +
                              " s after a scan at " + std::to_string(pending.t) + " s");
    if (has_pending && t != pending.t) flush();
    pending.t = t;
    has_pending = true;
    pending.scan.readings.push_back(parse_reading(f, c));
  }
  flush();
  return out;
}

Trajectory read_tum(const std::string& path) {
  TextReader reader(path);
  static const char* const kNames[8] = {"t", "tx", "ty", "tz", "qx", "qy", "qz", "qw"};
  Trajectory out;
  std::string line;
  while (reader.next(line)) {
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const LineFields f(reader, split_whitespace(line));
    f.expect_at_least(8, "t tx ty tz qx qy qz qw");
    double v[8];
    for (size_t i = 0; i < 8; ++i) v[i] = f.number(i, kNames[i]);
    const Eigen::Quaterniond q(v[7], v[4], v[5], v[6]);
    if (q.norm() < 1e-6) f.fail(4, "qx", "expected a unit quaternion, found all zeros");
    if (!out.empty() && v[0] < out.back().t)
      f.fail(0, "t", "time goes backwards: " + std::string(f.text(0, "t")) + " s after " +
                         std::to_string(out.back().t) + " s");
    out.push_back({v[0], Pose3(Eigen::Vector3d(v[1], v[2], v[3]), q)});
  }
  if (out.empty()) throw DataError(path + ": empty file, expected TUM lines 't tx ty tz qx qy qz qw'");
  return out;
}

bool interpolate_pose(const Trajectory& tr, double t, Pose3& pose) {
  if (tr.empty() || t < tr.front().t || t > tr.back().t) return false;
  auto hi = std::lower_bound(tr.begin(), tr.end(), t,
                             [](const StampedPose& p, double x) { return p.t < x; });
  if (hi->t == t || hi == tr.begin()) {
    pose = hi->pose;
    return true;
  }
  const StampedPose& a = *(hi - 1);
  const double u = (t - a.t) / (hi->t - a.t);
  pose = Pose3(a.pose.t + u * (hi->pose.t - a.pose.t), a.pose.q.slerp(u, hi->pose.q));
  return true;
}

}  // namespace wisp::wifi_csv
