// The wifi_csv source: scans grouped by time, TUM ground truth interpolated, roles, and a
// DataError naming file:line for bad logs.
#include "datasets_support.hpp"

namespace wisp::test {
namespace {

const char* const kTum = "# t tx ty tz qx qy qz qw\n0 0 0 0 0 0 0 1\n10 10 20 0 0 0 0 1\n";

std::string error_for(const std::string& file) {
  return data_error_of([&] { make_source("wifi_csv", "path: " + file + "\n"); });
}

TEST(DatasetsWifiCsv, ScansWithInterpolatedGroundTruth) {
  TempDir dir;
  const std::string csv = dir.write(
      "log.csv", "t,bssid,rssi_dbm,freq_mhz,ssid\n1,AA:00:00:00:00:01,-50,2412,home\n"
                 "1,aa:00:00:00:00:02,-60,5180,\n2.5,aa:00:00:00:00:01,-55,2412,home\n"
                 "2.5,aa:00:00:00:00:01,-45,2412,home\n12,aa:00:00:00:00:01,-45,2412,home\n");
  const std::string tum = dir.write("gt.tum", kTum);
  auto src = make_source("wifi_csv", "path: " + csv + "\ngroundtruth: " + tum + "\nrole: test\n");
  const auto samples = drain(*src.source);
  ASSERT_EQ(samples.size(), 4u);  // the scan at 12 s is past the ground truth
  expect_time_order(samples);
  EXPECT_EQ(samples[0].stream, "groundtruth");
  EXPECT_EQ(samples[0].as<GroundTruthSample>()->pose.t, Eigen::Vector3d(1, 2, 0));
  const auto& first = samples[1].as<WifiScan>()->readings;
  ASSERT_EQ(first.size(), 2u);
  EXPECT_EQ(first[0].bssid, "aa:00:00:00:00:01");
  EXPECT_EQ(first[0].ssid, "home");
  EXPECT_EQ(first[1].frequency_mhz, 5180);
  EXPECT_EQ(samples[3].as<WifiScan>()->readings.at(0).rssi_dbm, -45);  // strongest duplicate
  const auto m = src->metrics();
  EXPECT_EQ(m.at("scans"), 2);
  EXPECT_EQ(m.at("dropped.scans_outside_groundtruth"), 1);
  EXPECT_EQ(m.at("dropped.readings_duplicate_bssid"), 1);
}

TEST(DatasetsWifiCsv, RoleBothYieldsBothPoseStreams) {
  TempDir dir;
  const std::string csv = dir.write("log.csv", "t,bssid,rssi_dbm,freq_mhz\n1,aa:00:00:00:00:01,-50,2412\n");
  auto src = make_source("wifi_csv", "path: " + csv + "\ngroundtruth: " + dir.write("gt.tum", kTum) + "\n");
  const auto samples = drain(*src.source);
  ASSERT_EQ(samples.size(), 3u);
  EXPECT_EQ(samples[0].stream, "survey_pose");
  EXPECT_EQ(samples[1].stream, "groundtruth");
  EXPECT_EQ(samples[2].stream, "wifi");
}

// The header `wisp simulate` writes (frequency_mhz, age_s) reads as the documented one.
TEST(DatasetsWifiCsv, ReadsTheSimulatorsExportWithItsFrequencyColumnName) {
  TempDir dir;
  const std::string csv = dir.write("wifi.csv", "t,bssid,ssid,rssi_dbm,frequency_mhz,age_s\n"
                                                "0.3,02:00:00:00:00:00,wisp-0,-68,5200,0.3\n");
  auto src = make_source("wifi_csv", "path: " + csv + "\n");
  const auto samples = drain(*src.source);
  ASSERT_EQ(samples.size(), 1u);
  const auto& r = samples[0].as<WifiScan>()->readings.at(0);
  EXPECT_EQ(r.frequency_mhz, 5200);
  EXPECT_EQ(r.rssi_dbm, -68);
  EXPECT_DOUBLE_EQ(r.age_s, 0.3);
}

TEST(DatasetsWifiCsv, OutOfRangeRssiIsDroppedAndCounted) {
  TempDir dir;
  auto src = make_source("wifi_csv", "path: " + dir.write("l.csv", "t,bssid,rssi_dbm,freq_mhz\n"
                                                                   "1,a,-50,0\n1,b,3,0\n1,c,-121,0\n") + "\n");
  EXPECT_EQ(drain(*src.source).at(0).as<WifiScan>()->readings.size(), 1u);
  EXPECT_EQ(src->metrics().at("dropped.readings_rssi_out_of_range"), 2);
  EXPECT_EQ(src->metrics().at("warnings"), 2);
}

TEST(DatasetsWifiCsv, MalformedInputNamesFileLineAndColumn) {
  TempDir dir;
  const std::string h = "t,bssid,rssi_dbm,freq_mhz\n";
  std::string msg = error_for(dir.write("a.csv", h + "1,a,-50,2412\n2,b,-5o,2412\n"));
  EXPECT_NE(msg.find("a.csv:3: column 3 (rssi_dbm): expected a number, found '-5o'"),
            std::string::npos) << msg;
  msg = error_for(dir.write("b.csv", h + "1,a,-50,2412\n2,b,-50"));
  EXPECT_NE(msg.find("b.csv:3: expected 4 comma-separated fields as in the header, found 3"),
            std::string::npos) << msg;
  msg = error_for(dir.write("c.csv", h + "2,a,-50,2412\n1,b,-50,2412\n"));
  EXPECT_NE(msg.find("c.csv:3: column 1 (t): time goes backwards"), std::string::npos) << msg;
  msg = error_for(dir.write("d.csv", "t,bssid,freq_mhz\n"));
  EXPECT_NE(msg.find("d.csv:1: header: expected a column named rssi_dbm"), std::string::npos) << msg;
  msg = error_for(dir.write("e.csv", ""));
  EXPECT_NE(msg.find("e.csv: empty file"), std::string::npos) << msg;
  msg = error_for(dir.file("missing.csv"));
  EXPECT_NE(msg.find(dir.file("missing.csv") + ": cannot open"), std::string::npos) << msg;
  msg = data_error_of([&] {
    make_source("wifi_csv", "path: " + dir.write("f.csv", h) + "\ngroundtruth: " +
                                dir.write("g.tum", "0 0 0 0 0 0 0 1\n1 2 3\n") + "\n");
  });
  EXPECT_NE(msg.find("g.tum:2: expected 8 fields"), std::string::npos) << msg;
}

}  // namespace
}  // namespace wisp::test
