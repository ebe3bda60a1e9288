#pragma once
// Every key of the wifi_csv source, declared once (wisp/option_binding.hpp).
#include <optional>
#include <string>

#include "wisp/config.hpp"

namespace wisp::wifi_csv {

struct WifiCsvOptions {
  std::string path;  ///< the CSV of readings (required)
  std::optional<std::string> groundtruth;  ///< TUM trajectory interpolated at each scan
  std::string role = "both";  ///< where each scan's ground truth goes: map, test or both
  std::string stream_prefix;
};

Schema wifi_csv_schema();
/// Reads a validated config section.
WifiCsvOptions read_wifi_csv_options(const Config& config);

}  // namespace wisp::wifi_csv
