#pragma once
// Every key of the ujiindoorloc source, declared once (wisp/option_binding.hpp).
#include <optional>
#include <string>
#include <vector>

#include "uji_file.hpp"
#include "wisp/config.hpp"

namespace wisp::uji {

struct UjiOptions {
  std::string file;           ///< the CSV (required)
  std::string role = "map";   ///< what its rows are for: map, test or both
  std::optional<std::string> test_file;  ///< rows that follow, always test rows
  RowFilter filter;           ///< buildings and floors kept
  double period_s = 1;        ///< time between rows
  double floor_height_m = 4;  ///< z of a pose is FLOOR × this
  std::vector<double> origin = {0, 0};  ///< subtracted from (LONGITUDE, LATITUDE)
  std::string stream_prefix;
};

Schema uji_schema();
/// Reads a validated config section.
UjiOptions read_uji_options(const Config& config);

}  // namespace wisp::uji
