#pragma once
// Persistence of a WiFi map, so a robot can come back to a known building: DIR/aps.csv (the
// AP landmarks) and DIR/radiomap.csv (the fingerprints, which also hold every reading the
// mapping used, so a later run can keep refining the APs). Formats: see README.md.
#include <map>
#include <string>
#include <vector>

#include "ap_mapper.hpp"
#include "radio_map.hpp"

namespace wisp::wifi {

struct StoredMap {
  std::vector<ApEstimate> aps;
  std::vector<Fingerprint> fingerprints;
};

/// Writes DIR/aps.csv and DIR/radiomap.csv (creating DIR), numbers round-trip exactly.
void save_map(const std::string& dir, const std::map<std::string, ApEstimate>& aps,
              const std::vector<Fingerprint>& fingerprints);
/// Reads them back; a missing or malformed file is a DataError naming file and line.
StoredMap load_map(const std::string& dir);

}  // namespace wisp::wifi
