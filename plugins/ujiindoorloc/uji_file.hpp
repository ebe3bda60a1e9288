#pragma once
// One UJIIndoorLoc CSV file (trainingData.csv or validationData.csv): a header naming the
// columns, then one fingerprint a row.
#include <string>
#include <vector>

#include "wisp/sample.hpp"
#include "wisp/wifi_scan_checks.hpp"

namespace wisp::uji {

struct Fingerprint {
  size_t row = 0;      ///< 0-based data row (the header is not a row)
  double x = 0, y = 0; ///< LONGITUDE, LATITUDE: metres, projected
  int floor = 0;       ///< FLOOR
  int building = 0;    ///< BUILDINGID
  WifiScan scan;       ///< WAPxxx != 100, checked; BSSIDs are the column names lower-cased
};

struct RowFilter {
  std::vector<int64_t> buildings;  ///< keep only these BUILDINGIDs; empty: all
  std::vector<int64_t> floors;     ///< keep only these FLOORs; empty: all
};

struct UjiFile {
  std::vector<Fingerprint> rows;  ///< rows passing the filter with at least one reading
  size_t data_rows = 0;           ///< every data row of the file
  size_t filtered_rows = 0;       ///< dropped by the building/floor filter
  size_t empty_rows = 0;          ///< dropped: no AP heard (after the checks)
  size_t aps = 0;                 ///< WAP columns
};

/// Reads a UJIIndoorLoc CSV. A missing column, a row of the wrong length or a non-number is a
/// DataError naming file:line and the column.
UjiFile read_uji_file(const std::string& path, const RowFilter& filter, WifiScanCounts& counts);

}  // namespace wisp::uji
