// The ujiindoorloc source: row and AP counts on the real files, filters, roles, and a
// DataError naming file:line for bad CSVs.
#include "datasets_support.hpp"

namespace wisp::test {
namespace {

const char* const kUji = "wifi/ujiindoorloc";
const char* const kHeader = "WAP001,WAP002,WAP003,LONGITUDE,LATITUDE,FLOOR,BUILDINGID\n";

std::string error_for(const std::string& file) {
  return data_error_of([&] { make_source("ujiindoorloc", "file: " + file + "\n"); });
}

TEST(DatasetsUji, RealFilesHaveTheirRowsAnd520Aps) {
  WISP_REQUIRE_DATA(dir, kUji);
  auto src = make_source("ujiindoorloc", "file: " + dir + "/trainingData.csv\ntest_file: " + dir +
                                             "/validationData.csv\n");
  const auto m = src->metrics();
  EXPECT_EQ(m.at("rows"), 19937 + 1111);
  EXPECT_EQ(m.at("aps"), 520);
  EXPECT_EQ(m.at("scans") + m.at("dropped.scans_empty"), 19937 + 1111);
  const auto samples = drain(*src.source);
  expect_time_order(samples);
  EXPECT_EQ(count_stream(samples, "wifi"), m.at("scans"));
  EXPECT_EQ(count_stream(samples, "groundtruth"), 1111u);  // every validation row has APs
  EXPECT_EQ(count_stream(samples, "survey_pose") + count_stream(samples, "groundtruth"),
            count_stream(samples, "wifi"));
  // First training row: B1 F2 at (-7541.2643, 4864920.7782).
  const auto* pose = samples[0].as<GroundTruthSample>();
  ASSERT_TRUE(pose);
  EXPECT_NEAR(pose->pose.t.x(), -7541.2643, 1e-6);
  EXPECT_NEAR(pose->pose.t.y(), 4864920.7782, 1e-6);
  EXPECT_EQ(pose->pose.t.z(), 2 * 4.0);
  EXPECT_EQ(m.count("building.2.x_min"), 1u);
}

TEST(DatasetsUji, BuildingAndFloorFilters) {
  WISP_REQUIRE_DATA(dir, kUji);
  auto src = make_source("ujiindoorloc", "file: " + dir +
                                             "/validationData.csv\nbuildings: [0]\nfloors: [1]\n"
                                             "role: test\nfloor_height_m: 0\n");
  const auto m = src->metrics();
  EXPECT_GT(m.at("scans"), 0);
  EXPECT_EQ(m.at("scans") + m.at("dropped.rows_filtered") + m.at("dropped.scans_empty"), 1111);
  EXPECT_EQ(m.count("building.1.x_min"), 0u);
  for (const auto& s : drain(*src.source)) {
    EXPECT_NE(s.stream, "survey_pose");
    if (const auto* p = s.as<GroundTruthSample>()) EXPECT_EQ(p->pose.t.z(), 0.0);
  }
}

TEST(DatasetsUji, RowsBecomeScansAtSyntheticTimes) {
  TempDir dir;
  const std::string f = dir.write("u.csv", std::string(kHeader) + "-50,100,-120,1,2,3,0\n" +
                                               "100,100,100,5,6,0,0\n-60,-60,7,10,20,1,1\n");
  auto src = make_source("ujiindoorloc", "file: " + f + "\nperiod_s: 2\nrole: both\norigin: [1, 2]\n");
  const auto samples = drain(*src.source);
  ASSERT_EQ(samples.size(), 6u);  // row 1 is empty: dropped
  EXPECT_EQ(samples[0].stream, "survey_pose");
  EXPECT_EQ(samples[1].stream, "groundtruth");
  EXPECT_EQ(samples[2].stream, "wifi");
  EXPECT_EQ(samples[3].t, 4.0);  // row 2 × period_s
  EXPECT_EQ(samples[3].as<GroundTruthSample>()->pose.t, Eigen::Vector3d(9, 18, 4));
  const auto& r0 = samples[2].as<WifiScan>()->readings;
  ASSERT_EQ(r0.size(), 2u);
  EXPECT_EQ(r0[0].bssid, "wap001");
  EXPECT_EQ(r0[1].rssi_dbm, -120);
  const auto m = src->metrics();
  EXPECT_EQ(m.at("dropped.scans_empty"), 1);
  EXPECT_EQ(m.at("dropped.readings_rssi_out_of_range"), 1);  // the +7
}

TEST(DatasetsUji, MissingFileNamesThePath) {
  const std::string msg = error_for("/nonexistent/trainingData.csv");
  EXPECT_NE(msg.find("/nonexistent/trainingData.csv: cannot open"), std::string::npos) << msg;
}

TEST(DatasetsUji, ADirectoryOrDeviceWhereTheFileIsExpectedIsNamed) {
  TempDir dir;
  // Opening a directory succeeds on Linux and reads as nothing: it must not pass for 0 rows.
  std::string msg = error_for(dir.str());
  EXPECT_NE(msg.find(dir.str() + ": expected a regular file, found a directory"), std::string::npos)
      << msg;
  msg = error_for("/dev/zero");
  EXPECT_NE(msg.find("/dev/zero: expected a regular file, found a character device"),
            std::string::npos)
      << msg;
}

TEST(DatasetsUji, AnOverlongLineNamesFileAndLine) {
  TempDir dir;
  const std::string msg =
      error_for(dir.write("long.csv", std::string(kHeader) + std::string(2 << 20, '9') + "\n"));
  EXPECT_NE(msg.find("long.csv:2: the line is longer than 1 MiB"), std::string::npos) << msg;
  EXPECT_EQ(msg.find("line 2"), std::string::npos) << msg;  // file:line once, not repeated
}

TEST(DatasetsUji, EmptyFileAndMissingColumn) {
  TempDir dir;
  EXPECT_NE(error_for(dir.write("e.csv", "")).find("e.csv: empty file"), std::string::npos);
  const std::string msg = error_for(dir.write("h.csv", "WAP001,LONGITUDE,LATITUDE,FLOOR\n"));
  EXPECT_NE(msg.find("h.csv:1: header: expected a column named BUILDINGID"), std::string::npos)
      << msg;
}

TEST(DatasetsUji, TruncatedRowNamesFileAndLine) {
  TempDir dir;
  const std::string msg =
      error_for(dir.write("t.csv", std::string(kHeader) + "-50,100,100,1,2,3,0\n-50,100,1"));
  EXPECT_NE(msg.find("t.csv:3: expected 7 fields"), std::string::npos) << msg;
  EXPECT_NE(msg.find("found 3"), std::string::npos) << msg;
}

TEST(DatasetsUji, NonNumberNamesTheColumn) {
  TempDir dir;
  const std::string msg =
      error_for(dir.write("n.csv", std::string(kHeader) + "-50,100,100,1,2,3,0\n-50,abc,100,1,2,3,0\n"));
  EXPECT_NE(msg.find("n.csv:3: column 2 (WAP002): expected a number, found 'abc'"),
            std::string::npos)
      << msg;
}

}  // namespace
}  // namespace wisp::test
