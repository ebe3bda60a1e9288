#include "uji_file.hpp"

#include <algorithm>

#include "wisp/error.hpp"
#include "wisp/text_reader.hpp"

namespace wisp::uji {
namespace {

// UJIIndoorLoc writes +100 dBm for an AP that was not heard.
constexpr double kNotHeard = 100.0;

struct Columns {
  std::vector<std::string> names;
  std::vector<size_t> waps;  // indices of the WAPxxx columns
  size_t longitude = 0, latitude = 0, floor = 0, building = 0;
};

Columns read_header(TextReader& reader) {
  std::string line;
  if (!reader.next(line))
    throw DataError(reader.path() +
                    ": empty file, expected a UJIIndoorLoc CSV header (WAP001,...,LONGITUDE,...)");
  Columns c;
  for (std::string_view f : split_fields(line, ',')) {
    std::string name(trim(f));
    if (name.size() >= 2 && name.front() == '"' && name.back() == '"')
      name = name.substr(1, name.size() - 2);
    c.names.push_back(name);
  }
  auto find = [&](const char* name) {
    const auto it = std::find(c.names.begin(), c.names.end(), name);
    if (it == c.names.end())
      reader.fail(std::string("header: expected a column named ") + name + ", found none");
    return static_cast<size_t>(it - c.names.begin());
  };
  c.longitude = find("LONGITUDE");
  c.latitude = find("LATITUDE");
  c.floor = find("FLOOR");
  c.building = find("BUILDINGID");
  for (size_t i = 0; i < c.names.size(); ++i)
    if (c.names[i].rfind("WAP", 0) == 0) c.waps.push_back(i);
  if (c.waps.empty()) reader.fail("header: expected WAP001, WAP002, ... columns, found none");
  return c;
}

bool keep(const std::vector<int64_t>& allowed, int value) {
  return allowed.empty() || std::find(allowed.begin(), allowed.end(), value) != allowed.end();
}

}  // namespace

UjiFile read_uji_file(const std::string& path, const RowFilter& filter, WifiScanCounts& counts) {
  TextReader reader(path);
  const Columns c = read_header(reader);
  std::vector<std::string> bssids;
  for (size_t i : c.waps) bssids.push_back(to_lower_ascii(c.names[i]));
  const std::string layout = std::to_string(c.names.size()) + " comma-separated columns as " +
                             "in the header";
  UjiFile out;
  out.aps = c.waps.size();
  std::string line;
  while (reader.next(line)) {
    if (trim(line).empty()) continue;
    const LineFields f(reader, split_fields(line, ','));
    f.expect_at_least(c.names.size(), layout);
    if (f.size() > c.names.size())
      reader.fail("expected " + layout + ", found " + std::to_string(f.size()));
    const size_t row = out.data_rows++;
    Fingerprint fp;
    fp.row = row;
    fp.floor = static_cast<int>(f.integer(c.floor, "FLOOR"));
    fp.building = static_cast<int>(f.integer(c.building, "BUILDINGID"));
    if (!keep(filter.buildings, fp.building) || !keep(filter.floors, fp.floor)) {
      ++out.filtered_rows;
      continue;
    }
    fp.x = f.number(c.longitude, "LONGITUDE");
    fp.y = f.number(c.latitude, "LATITUDE");
    for (size_t k = 0; k < c.waps.size(); ++k) {
      const double v = f.number(c.waps[k], c.names[c.waps[k]]);
      if (v == kNotHeard) continue;
      WifiReading r;
      r.bssid = bssids[k];
      r.rssi_dbm = v;
      fp.scan.readings.push_back(std::move(r));
    }
    check_wifi_scan(fp.scan, counts);
    if (fp.scan.readings.empty()) {
      ++out.empty_rows;
      continue;
    }
    out.rows.push_back(std::move(fp));
  }
  return out;
}

}  // namespace wisp::uji
