#include "map_io.hpp"

#include <filesystem>
#include <fstream>
#include <limits>
#include <memory>
#include <sstream>

#include "wisp/error.hpp"
#include "wisp/text_reader.hpp"

namespace wisp::wifi {
namespace {

namespace fs = std::filesystem;
constexpr const char* kApsHeader = "ap_id,x_m,y_m,p0_dbm,eta,sigma_db,observations,cov_xx,cov_xy,cov_yy";
constexpr const char* kRadioHeader = "fingerprint,t_s,x_m,y_m,ap_id,rssi_dbm";

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  if (!line.empty() && line.back() == ',') out.emplace_back();
  return out;
}

double number(const std::string& s, const std::string& file, size_t line, const char* what) {
  try {
    size_t used = 0;
    const double v = std::stod(s, &used);
    if (used == s.size()) return v;
  } catch (const std::exception&) {
  }
  throw DataError(file + ":" + std::to_string(line) + ": expected a number for " + what +
                  ", found '" + s + "'");
}

// A map file after its header line; TextReader bounds each line and refuses non-files.
std::unique_ptr<TextReader> open(const std::string& file, const char* header) {
  auto in = std::make_unique<TextReader>(file);
  std::string first;
  if (!in->next(first) || first != header)
    throw DataError(file + ":1: expected the header '" + std::string(header) + "', found '" +
                    first + "'");
  return in;
}

}  // namespace

void save_map(const std::string& dir, const std::map<std::string, ApEstimate>& aps,
              const std::vector<Fingerprint>& fingerprints) {
  fs::create_directories(dir);
  const std::string af = (fs::path(dir) / "aps.csv").string();
  std::ofstream a(af);
  a.precision(std::numeric_limits<double>::max_digits10);
  a << kApsHeader << "\n";
  for (const auto& [id, e] : aps)
    a << id << "," << e.position.x() << "," << e.position.y() << "," << e.p0_dbm << "," << e.eta
      << "," << e.sigma_db << "," << e.observations << "," << e.covariance(0, 0) << ","
      << e.covariance(0, 1) << "," << e.covariance(1, 1) << "\n";
  const std::string rf = (fs::path(dir) / "radiomap.csv").string();
  std::ofstream r(rf);
  r.precision(std::numeric_limits<double>::max_digits10);
  r << kRadioHeader << "\n";
  for (size_t i = 0; i < fingerprints.size(); ++i)
    for (const auto& rd : fingerprints[i].readings)
      r << i << "," << fingerprints[i].t << "," << fingerprints[i].position.x() << ","
        << fingerprints[i].position.y() << "," << rd.ap << "," << rd.rssi_dbm << "\n";
  if (!a || !r) throw Error("cannot write the WiFi map to " + dir, kExitFailure);
}

StoredMap load_map(const std::string& dir) {
  StoredMap out;
  const std::string af = (fs::path(dir) / "aps.csv").string();
  {
    const auto in = open(af, kApsHeader);
    std::string line;
    while (in->next(line)) {
      const size_t n = in->line_number();
      if (line.empty()) continue;
      const auto f = split(line);
      if (f.size() != 10)
        throw DataError(af + ":" + std::to_string(n) + ": expected 10 comma-separated fields, found " +
                        std::to_string(f.size()));
      ApEstimate e;
      e.id = f[0];
      e.position = {number(f[1], af, n, "x_m"), number(f[2], af, n, "y_m")};
      e.p0_dbm = number(f[3], af, n, "p0_dbm");
      e.eta = number(f[4], af, n, "eta");
      e.sigma_db = number(f[5], af, n, "sigma_db");
      e.observations = static_cast<int>(number(f[6], af, n, "observations"));
      e.covariance << number(f[7], af, n, "cov_xx"), number(f[8], af, n, "cov_xy"),
          number(f[8], af, n, "cov_xy"), number(f[9], af, n, "cov_yy");
      out.aps.push_back(e);
    }
  }
  const std::string rf = (fs::path(dir) / "radiomap.csv").string();
  const auto in = open(rf, kRadioHeader);
  std::string line;
  long last = -1;
  while (in->next(line)) {
    const size_t n = in->line_number();
    if (line.empty()) continue;
    const auto f = split(line);
    if (f.size() != 6)
      throw DataError(rf + ":" + std::to_string(n) + ": expected 6 comma-separated fields, found " +
                      std::to_string(f.size()));
    const long idx = static_cast<long>(number(f[0], rf, n, "fingerprint"));
    if (idx != last) {
      if (idx < last)
        throw DataError(rf + ":" + std::to_string(n) + ": fingerprint numbers must not decrease");
      Fingerprint fp;
      fp.t = number(f[1], rf, n, "t_s");
      fp.position = {number(f[2], rf, n, "x_m"), number(f[3], rf, n, "y_m")};
      out.fingerprints.push_back(fp);
      last = idx;
    }
    out.fingerprints.back().readings.push_back({f[4], number(f[5], rf, n, "rssi_dbm")});
  }
  return out;
}

}  // namespace wisp::wifi
