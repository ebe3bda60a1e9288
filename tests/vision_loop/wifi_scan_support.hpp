#pragma once
// A WiFi scan written as {AP id, RSSI dBm} pairs, for the tests of vision_orb's WiFi gates.
#include <initializer_list>
#include <utility>

#include "wisp/sample.hpp"

namespace wisp::vision::test {

inline WifiScan scan(std::initializer_list<std::pair<const char*, double>> readings) {
  WifiScan s;
  for (const auto& [id, rssi] : readings) s.readings.push_back({id, "", rssi, 2412, 0});
  return s;
}

}  // namespace wisp::vision::test
