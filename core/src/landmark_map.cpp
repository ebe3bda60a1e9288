#include "wisp/landmark_map.hpp"

#include <algorithm>
#include <cmath>
#include <optional>
#include <set>

#include "wisp/text_reader.hpp"

namespace wisp {
namespace {

// Index of the first of `names` in the header, or nullopt.
std::optional<size_t> column(const std::vector<std::string>& header,
                             std::initializer_list<const char*> names) {
  for (const char* n : names) {
    const auto it = std::find(header.begin(), header.end(), n);
    if (it != header.end()) return static_cast<size_t>(it - header.begin());
  }
  return std::nullopt;
}

}  // namespace

std::vector<LandmarkEstimate> read_landmark_map(const std::string& path) {
  TextReader in(path);
  std::string line;
  do {
    if (!in.next(line)) in.fail("empty landmark map, expected a header such as id,x,y,p0_dbm,eta");
  } while (trim(line).empty() || trim(line)[0] == '#');
  const std::string header_line = line;
  std::vector<std::string> header;
  for (std::string_view f : split_fields(line, ',')) header.emplace_back(trim(f));
  const auto id = column(header, {"id", "ap_id", "bssid"});
  const auto x = column(header, {"x", "x_m"});
  const auto y = column(header, {"y", "y_m"});
  if (!id || !x || !y)
    in.fail("expected a header naming an id (id, ap_id or bssid) and x, y columns (x or x_m, "
            "y or y_m), found '" + header_line + "'");
  const auto z = column(header, {"z", "z_m"});
  const auto p0 = column(header, {"p0_dbm"});
  const auto eta = column(header, {"eta"});
  size_t needed = std::max({*id, *x, *y});
  for (const auto& c : {z, p0, eta})
    if (c) needed = std::max(needed, *c);
  std::vector<LandmarkEstimate> out;
  std::set<std::string> seen;
  while (in.next(line)) {
    if (trim(line).empty() || trim(line)[0] == '#') continue;
    const LineFields f(in, split_fields(line, ','));
    f.expect_at_least(needed + 1, header_line);
    LandmarkEstimate l;
    l.id = std::string(trim(f.text(*id, header[*id])));
    if (l.id.empty()) f.fail(*id, header[*id], "expected a landmark id, found an empty field");
    if (!seen.insert(l.id).second) f.fail(*id, header[*id], "landmark '" + l.id + "' is listed twice");
    l.position = Eigen::Vector3d(f.number(*x, header[*x]), f.number(*y, header[*y]),
                                 z ? f.number(*z, header[*z]) : 0.0);
    if (p0) l.p0_dbm = f.number(*p0, header[*p0]);
    if (eta) l.eta = f.number(*eta, header[*eta]);
    out.push_back(std::move(l));
  }
  return out;
}

}  // namespace wisp
