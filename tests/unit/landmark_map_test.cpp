// read_landmark_map: the simulator's and wifi_rssi's aps.csv, beacons without path loss, and
// DataErrors naming file:line.
#include "wisp/landmark_map.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "e2e/wisp_cli.hpp"
#include "wisp/error.hpp"

namespace wisp {
namespace {

using test::TempDir;

std::string error_of(const std::string& path) {
  try {
    read_landmark_map(path);
  } catch (const DataError& e) {
    return e.what();
  }
  return "";
}

TEST(LandmarkMap, ReadsTheSimulatorsApList) {
  TempDir d;
  const auto m = read_landmark_map(d.write(
      "aps.csv", "bssid,ssid,x,y,z,p0_dbm,eta,frequency_mhz\n"
                 "02:00:00:00:00:00,wisp-0,13.46,10.69,2.5,-32.6,2.7,5200\n"));
  ASSERT_EQ(m.size(), 1u);
  EXPECT_EQ(m[0].id, "02:00:00:00:00:00");
  EXPECT_EQ(m[0].position, Eigen::Vector3d(13.46, 10.69, 2.5));
  EXPECT_DOUBLE_EQ(m[0].p0_dbm, -32.6);
  EXPECT_DOUBLE_EQ(m[0].eta, 2.7);
}

TEST(LandmarkMap, ReadsWifiRssisSavedMapAndBeaconsWithoutPathLoss) {
  TempDir d;
  const auto aps = read_landmark_map(
      d.write("a.csv", "# saved by wifi_rssi\nap_id,x_m,y_m,p0_dbm,eta,sigma_db\nab,1,2,-40,2,5\n"));
  ASSERT_EQ(aps.size(), 1u);
  EXPECT_EQ(aps[0].position, Eigen::Vector3d(1, 2, 0));
  const auto beacons = read_landmark_map(d.write("b.csv", "id,x,y\nwest,0,0\neast,100,0\n"));
  ASSERT_EQ(beacons.size(), 2u);
  EXPECT_TRUE(std::isnan(beacons[1].p0_dbm));
  EXPECT_EQ(beacons[1].position.x(), 100);
}

TEST(LandmarkMap, MalformedFilesNameFileAndLine) {
  TempDir d;
  EXPECT_NE(error_of(d.write("h.csv", "name,x,y\na,1,2\n")).find("h.csv:1"), std::string::npos);
  const std::string bad = error_of(d.write("n.csv", "id,x,y\na,1,2\nb,one,2\n"));
  EXPECT_NE(bad.find("n.csv:3"), std::string::npos) << bad;
  const std::string twice = error_of(d.write("t.csv", "id,x,y\na,1,2\na,3,4\n"));
  EXPECT_NE(twice.find("t.csv:3"), std::string::npos) << twice;
  EXPECT_NE(twice.find("listed twice"), std::string::npos) << twice;
  EXPECT_NE(error_of(d.write("e.csv", "")).find("empty landmark map"), std::string::npos);
}

}  // namespace
}  // namespace wisp
