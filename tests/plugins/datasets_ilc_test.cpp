// The ilc source: counts, interpolation and walk splits on the real F4 floor, and a DataError
// naming file:line for every kind of bad path file.
#include <filesystem>

#include "datasets_support.hpp"

namespace wisp::test {
namespace {

const char* const kIlc = "wifi/ilc-site2-F4/path_data_files";

std::string wifi_line(const std::string& t, const std::string& bssid, const std::string& rssi,
                      const std::string& last_seen = "1500") {
  return t + "\tTYPE_WIFI\tnet\t" + bssid + "\t" + rssi + "\t2437\t" + last_seen + "\n";
}

// A folder with one walk: line 1 a header, line 2 a waypoint at 1000 ms (0, 0), then `body`
// (from line 3), then a waypoint at 3000 ms (10, 20).
std::string one_walk(const TempDir& dir, const std::string& body) {
  std::filesystem::create_directories(dir.file("walks"));
  dir.write("walks/w.txt",
            "#\tstartTime:1000\n1000\tTYPE_WAYPOINT\t0\t0\n" + body + "3000\tTYPE_WAYPOINT\t10\t20\n");
  return dir.file("walks");
}

std::string error_for(const std::string& folder) {
  return data_error_of([&] { make_source("ilc", "path: " + folder + "\n"); });
}

TEST(DatasetsIlc, RealFloorHas26WalksAnd406Scans) {
  WISP_REQUIRE_DATA(dir, kIlc);
  auto src = make_source("ilc", "path: " + dir + "\nmax_age_s: 1e9\n");
  const auto m = src->metrics();
  EXPECT_EQ(m.at("walks"), 26);
  EXPECT_EQ(m.at("walks_map"), 26);
  EXPECT_EQ(m.at("walks_test"), 0);
  EXPECT_EQ(m.at("scans"), 406);
  EXPECT_EQ(m.at("dropped.readings_stale"), 0);
  EXPECT_NEAR(m.at("floor_width_m"), 236.71, 0.01);
  EXPECT_EQ(*src->size_hint(), 812u);
  const auto samples = drain(*src.source);
  EXPECT_EQ(count_stream(samples, "survey_pose"), 406u);
  EXPECT_EQ(count_stream(samples, "groundtruth"), 0u);
  EXPECT_EQ(count_stream(samples, "wifi"), 406u);
  expect_time_order(samples);
}

TEST(DatasetsIlc, DefaultMaxAgeDropsCachedReadings) {
  WISP_REQUIRE_DATA(dir, kIlc);
  auto src = make_source("ilc", "path: " + dir + "\n");
  const auto m = src->metrics();
  EXPECT_GT(m.at("dropped.readings_stale"), 30000);  // about half are older than 5 s
  for (const auto& s : drain(*src.source))
    if (const auto* scan = s.as<WifiScan>())
      for (const auto& r : scan->readings) ASSERT_LE(r.age_s, 5.0);
}

TEST(DatasetsIlc, PoseIsInterpolatedBetweenWaypoints) {
  WISP_REQUIRE_DATA(dir, kIlc);
  // Walk 0 (5dd3a325...): first scan at 1574149354259 ms, between the waypoints
  // 1574149352225 (179.1952, 98.15773) and 1574149354842 (181.40802, 102.090324).
  auto src = make_source("ilc", "path: " + dir + "\nmap_walks: [5dd3a32544333f00067aa5ab]\n");
  const auto samples = drain(*src.source);
  ASSERT_GE(samples.size(), 2u);
  const auto* pose = samples[0].as<GroundTruthSample>();
  ASSERT_TRUE(pose);
  EXPECT_EQ(samples[0].stream, "survey_pose");
  const double u = (1574149354259.0 - 1574149352225.0) / (1574149354842.0 - 1574149352225.0);
  EXPECT_NEAR(pose->pose.t.x(), 179.1952 + u * (181.40802 - 179.1952), 1e-9);
  EXPECT_NEAR(pose->pose.t.y(), 98.15773 + u * (102.090324 - 98.15773), 1e-9);
  EXPECT_EQ(pose->pose.t.z(), 0.0);
  EXPECT_DOUBLE_EQ(samples[0].t, 1574149354.259);
  const auto* scan = samples[1].as<WifiScan>();
  ASSERT_TRUE(scan);
  EXPECT_EQ(samples[1].t, samples[0].t);
  ASSERT_FALSE(scan->readings.empty());
  EXPECT_EQ(scan->readings[0].bssid, "04:40:a9:a1:6b:73");
  EXPECT_EQ(scan->readings[0].rssi_dbm, -43);
  EXPECT_EQ(scan->readings[0].frequency_mhz, 2437);
  EXPECT_NEAR(scan->readings[0].age_s, 1.649, 1e-9);
  EXPECT_EQ(scan->readings[1].ssid, "JOY CITY");
}

TEST(DatasetsIlc, LeaveOneOutYieldsTheTestWalkLastOnGroundtruth) {
  WISP_REQUIRE_DATA(dir, kIlc);
  auto src = make_source("ilc", "path: " + dir + "\nleave_out: 3\nmax_age_s: 1e9\n");
  const auto m = src->metrics();
  EXPECT_EQ(m.at("walks_map"), 25);
  EXPECT_EQ(m.at("walks_test"), 1);
  EXPECT_EQ(m.at("walk.25.test"), 1);
  EXPECT_EQ(m.at("walk.25.file_index"), 3);
  const auto samples = drain(*src.source);
  expect_time_order(samples);
  EXPECT_EQ(count_stream(samples, "groundtruth"), m.at("walk.25.scans"));
  bool in_test = false;
  double last_map_t = 0, first_test_t = 0;
  for (const auto& s : samples) {
    if (s.stream == "groundtruth" && !in_test) {
      in_test = true;
      first_test_t = s.t;
    }
    if (s.stream == "survey_pose") {
      ASSERT_FALSE(in_test) << "a mapping pose after the test walk began";
      last_map_t = s.t;
    }
  }
  EXPECT_NEAR(first_test_t - last_map_t, 10.0, 1e-6);  // walk_gap_s
}

TEST(DatasetsIlc, ExplicitSplitByIndexAndName) {
  WISP_REQUIRE_DATA(dir, kIlc);
  auto src = make_source("ilc", "path: " + dir +
                                    "\nmap_walks: [0, 5dd3a33227889b0006b76d2d.txt]\ntest_walks: [2]\n");
  const auto m = src->metrics();
  EXPECT_EQ(m.at("walks"), 3);
  EXPECT_EQ(m.at("walk.1.file_index"), 1);
  EXPECT_EQ(m.at("walk.2.test"), 1);
  EXPECT_THROW(make_source("ilc", "path: " + dir + "\nmap_walks: [nope]\n"), ConfigError);
  EXPECT_THROW(make_source("ilc", "path: " + dir + "\nmap_walks: [1]\ntest_walks: [1]\n"),
               ConfigError);
  EXPECT_THROW(make_source("ilc", "path: " + dir + "\nleave_out: 26\n"), ConfigError);
}

TEST(DatasetsIlc, MissingFolderNamesThePath) {
  const std::string msg = error_for("/nonexistent/ilc_walks");
  EXPECT_NE(msg.find("/nonexistent/ilc_walks"), std::string::npos) << msg;
}

TEST(DatasetsIlc, TruncatedLineNamesFileAndLine) {
  TempDir dir;
  std::filesystem::create_directories(dir.file("walks"));
  // The file ends in the middle of its third line, as a cut-off download would.
  dir.write("walks/w.txt", "1000\tTYPE_WAYPOINT\t0\t0\n" +
                               wifi_line("2000", "aa:bb:cc:dd:ee:01", "-50") +
                               "2000\tTYPE_WIFI\tnet\taa:bb:cc");
  const std::string msg = error_for(dir.file("walks"));
  EXPECT_NE(msg.find(dir.file("walks/w.txt") + ":3: expected 7 fields"), std::string::npos) << msg;
  EXPECT_NE(msg.find("found 4 (truncated line?)"), std::string::npos) << msg;
}

TEST(DatasetsIlc, NonNumberNamesTheColumn) {
  TempDir dir;
  const std::string msg = error_for(one_walk(dir, wifi_line("2000", "aa:bb:cc:dd:ee:01", "-5x")));
  EXPECT_NE(msg.find("w.txt:3: column 5 (rssi_dbm): expected a number, found '-5x'"),
            std::string::npos)
      << msg;
}

TEST(DatasetsIlc, MissingColumnNamesTheLine) {
  TempDir dir;
  const std::string msg =
      error_for(one_walk(dir, "2000\tTYPE_WAYPOINT\t5\n"));  // y_m missing
  EXPECT_NE(msg.find("w.txt:3: expected 4 fields (t_ms, TYPE_WAYPOINT, x_m, y_m), found 3"),
            std::string::npos)
      << msg;
}

TEST(DatasetsIlc, ExtraFieldsNameTheLine) {
  TempDir dir;
  // A WiFi line with an eighth field: a shifted or merged line, not one to read by position.
  std::string line = wifi_line("2000", "aa:bb:cc:dd:ee:01", "-50");
  line.insert(line.size() - 1, "\t77");
  const std::string msg = error_for(one_walk(dir, line));
  EXPECT_NE(msg.find("w.txt:3: expected 7 tab-separated fields (t_ms, TYPE_WIFI, ssid, bssid, "
                     "rssi_dbm, freq_mhz, last_seen_ms), found 8 (extra fields)"),
            std::string::npos)
      << msg;
  TempDir dir2;
  const std::string waypoint = error_for(one_walk(dir2, "2000\tTYPE_WAYPOINT\t5\t6\t7\n"));
  EXPECT_NE(waypoint.find("w.txt:3: expected 4 tab-separated fields"), std::string::npos)
      << waypoint;
}

TEST(DatasetsIlc, EmptyFileIsAnError) {
  TempDir dir;
  std::filesystem::create_directories(dir.file("walks"));
  dir.write("walks/w.txt", "");
  const std::string msg = error_for(dir.file("walks"));
  EXPECT_NE(msg.find(dir.file("walks/w.txt") + ": empty file"), std::string::npos) << msg;
}

TEST(DatasetsIlc, TimeGoingBackwardsNamesTheLine) {
  TempDir dir;
  const std::string msg = error_for(one_walk(
      dir, wifi_line("2000", "aa:bb:cc:dd:ee:01", "-50") + wifi_line("1999", "aa:bb:cc:dd:ee:02", "-50")));
  EXPECT_NE(msg.find("w.txt:4: column 1 (t_ms): time goes backwards"), std::string::npos) << msg;
}

TEST(DatasetsIlc, DuplicateBssidKeepsTheStrongestAndOutOfRangeIsDropped) {
  TempDir dir;
  const std::string folder = one_walk(
      dir, wifi_line("2000", "AA:BB:CC:DD:EE:01", "-70") + wifi_line("2000", "aa:bb:cc:dd:ee:01", "-40") +
               wifi_line("2000", "aa:bb:cc:dd:ee:02", "5") + wifi_line("2000", "aa:bb:cc:dd:ee:03", "-130") +
               wifi_line("2000", "aa:bb:cc:dd:ee:04", "-80"));
  auto src = make_source("ilc", "path: " + folder + "\n");
  const auto samples = drain(*src.source);
  ASSERT_EQ(samples.size(), 2u);
  const auto* pose = samples[0].as<GroundTruthSample>();
  ASSERT_TRUE(pose);
  EXPECT_NEAR(pose->pose.t.x(), 5.0, 1e-12);  // halfway between the waypoints
  EXPECT_NEAR(pose->pose.t.y(), 10.0, 1e-12);
  const auto* scan = samples[1].as<WifiScan>();
  ASSERT_TRUE(scan);
  ASSERT_EQ(scan->readings.size(), 2u);
  EXPECT_EQ(scan->readings[0].bssid, "aa:bb:cc:dd:ee:01");
  EXPECT_EQ(scan->readings[0].rssi_dbm, -40);
  EXPECT_EQ(scan->readings[1].bssid, "aa:bb:cc:dd:ee:04");
  const auto m = src->metrics();
  EXPECT_EQ(m.at("dropped.readings_duplicate_bssid"), 1);
  EXPECT_EQ(m.at("dropped.readings_rssi_out_of_range"), 2);
  EXPECT_EQ(m.at("warnings"), 3);
}

TEST(DatasetsIlc, ScansOutsideTheWaypointsAreDropped) {
  TempDir dir;
  std::filesystem::create_directories(dir.file("walks"));
  dir.write("walks/w.txt", "1000\tTYPE_WAYPOINT\t0\t0\n" + wifi_line("500", "aa:bb:cc:dd:ee:01", "-50", "400") +
                               wifi_line("2000", "aa:bb:cc:dd:ee:01", "-50") +
                               "3000\tTYPE_WAYPOINT\t10\t20\n" +
                               wifi_line("3500", "aa:bb:cc:dd:ee:01", "-50", "3400"));
  auto src = make_source("ilc", "path: " + dir.file("walks") + "\n");
  EXPECT_EQ(src->metrics().at("scans"), 1);
  EXPECT_EQ(src->metrics().at("dropped.scans_outside_waypoints"), 2);
}

}  // namespace
}  // namespace wisp::test

namespace wisp::test {
namespace {

// A synthetic walk for the emulated odometry: east 10 m in 10 s, then north 10 m in 10 s;
// scans at 1, 5, 12 and 19 s.
std::string l_walk(const TempDir& dir) {
  std::filesystem::create_directories(dir.file("l"));
  std::string body = "0\tTYPE_WAYPOINT\t0\t0\n10000\tTYPE_WAYPOINT\t10\t0\n";
  for (const char* t : {"1000", "5000", "12000", "19000"}) body += wifi_line(t, "aa", "-50", t);
  body += "20000\tTYPE_WAYPOINT\t10\t10\n";
  dir.write("l/w.txt", body);
  return dir.file("l");
}

std::vector<std::pair<double, Pose2>> odometry_of(const std::vector<Sample>& samples) {
  std::vector<std::pair<double, Pose2>> out;
  for (const auto& s : samples)
    if (const auto* o = s.as<OdometrySample>()) out.emplace_back(s.t, o->pose.to_pose2());
  return out;
}

TEST(DatasetsIlcOdometry, NoiselessOdometryIsTheGroundTruthAtRateAndAtEveryScan) {
  TempDir dir;
  auto src = make_source("ilc", "path: " + l_walk(dir) + "\nodometry: {enabled: true, rate_hz: 1}\n");
  const auto samples = drain(*src.source);
  expect_time_order(samples);
  const auto odom = odometry_of(samples);
  // 1 s grid between the first and the last scan (1..19 s), the scans' times among them.
  ASSERT_EQ(odom.size(), 19u);
  EXPECT_DOUBLE_EQ(odom.front().first, 1.0);
  EXPECT_DOUBLE_EQ(odom.back().first, 19.0);
  // Starts at the true pose; heading along the segment: east, then north after 10 s.
  EXPECT_NEAR(odom[0].second.x, 1.0, 1e-9);
  EXPECT_NEAR(odom[0].second.theta, 0.0, 1e-9);
  EXPECT_NEAR(odom[11].second.x, 10.0, 1e-9);  // t = 12 s
  EXPECT_NEAR(odom[11].second.y, 2.0, 1e-9);
  EXPECT_NEAR(odom[11].second.theta, M_PI / 2, 1e-9);
  // Each scan's odometry sample comes after its pose and before the scan.
  for (size_t i = 0; i + 2 < samples.size(); ++i)
    if (samples[i + 2].as<WifiScan>()) {
      EXPECT_TRUE(samples[i].as<GroundTruthSample>());
      EXPECT_TRUE(samples[i + 1].as<OdometrySample>());
      EXPECT_DOUBLE_EQ(samples[i + 1].t, samples[i + 2].t);
    }
  const auto m = src->metrics();
  EXPECT_EQ(m.at("odometry.samples"), 19);
  EXPECT_NEAR(m.at("odometry.distance_m"), 9.0 + 9.0, 1e-9);
}

TEST(DatasetsIlcOdometry, NoiseIsSeededAndDriftsLikeARandomWalk) {
  TempDir dir;
  const std::string yaml = "path: " + l_walk(dir) +
                           "\nodometry: {enabled: true, rate_hz: 2, noise_trans: 0.1, "
                           "noise_rot: 0.1, noise_rot_per_m: 0.05}\n";
  const auto a = odometry_of(drain(*make_source("ilc", yaml).source));
  const auto b = odometry_of(drain(*make_source("ilc", yaml).source));
  ASSERT_EQ(a.size(), b.size());
  EXPECT_EQ(a.back().second.x, b.back().second.x);  // same seed, same draws
  // Not the truth any more, but close: 18 m walked with a few percent of error.
  const Pose2 end = a.back().second;
  EXPECT_GT(std::hypot(end.x - 10.0, end.y - 9.0), 1e-6);
  EXPECT_LT(std::hypot(end.x - 10.0, end.y - 9.0), 3.0);
}

TEST(DatasetsIlcOdometry, ReferenceMapBecomesTheGroundTruthLandmarks) {
  TempDir dir;
  const std::string map = dir.write("aps.csv",
                                    "# a note\nap_id,x_m,y_m,p0_dbm\naa,1.5,2,-40\nbb,3,-4,-45\n");
  auto src = make_source("ilc", "path: " + l_walk(dir) + "\nreference_map: " + map + "\n");
  const auto lms = src->groundtruth_landmarks();
  ASSERT_EQ(lms.size(), 2u);
  EXPECT_EQ(lms[1].id, "bb");
  EXPECT_DOUBLE_EQ(lms[1].position.y(), -4.0);
  dir.write("bad.csv", "ap_id,x_m,y_m\naa,1.5,north\n");
  const std::string e = data_error_of(
      [&] { make_source("ilc", "path: " + l_walk(dir) + "\nreference_map: " + dir.file("bad.csv") + "\n"); });
  EXPECT_NE(e.find("bad.csv:2"), std::string::npos) << e;
  EXPECT_NE(e.find("y_m"), std::string::npos) << e;
}

}  // namespace
}  // namespace wisp::test

namespace wisp::test {
namespace {

const char* const kIlcImu = "wifi/ilc-site1-F2/path_data_files";

std::string imu_lines(const std::string& t) {
  return t + "\tTYPE_ACCELEROMETER\t0.1\t0.2\t9.8\t2\n" + t +
         "\tTYPE_GYROSCOPE\t0.01\t0.02\t0.03\t3\n" + t +
         "\tTYPE_ROTATION_VECTOR\t0\t0\t0.38268343\t3\n";
}

TEST(DatasetsIlcImu, LinesOfOneTimeAreOneSampleOnTheImuStream) {
  TempDir dir;
  const std::string folder =
      one_walk(dir, imu_lines("1500") + imu_lines("1520") + wifi_line("2000", "aa:bb", "-50"));
  auto src = make_source("ilc", "path: " + folder + "\n");
  const auto samples = drain(*src.source);
  ASSERT_EQ(count_stream(samples, "imu"), 2u);
  expect_time_order(samples);
  const ImuSample* imu = nullptr;
  for (const auto& s : samples)
    if (s.stream == "imu") imu = s.as<ImuSample>();
  ASSERT_NE(imu, nullptr);
  ASSERT_TRUE(imu->accelerometer && imu->gyroscope && imu->orientation);
  EXPECT_DOUBLE_EQ(imu->accelerometer->z(), 9.8);
  EXPECT_DOUBLE_EQ(imu->gyroscope->y(), 0.02);
  // x y z of a unit quaternion, w implied: 45° about the world's up.
  EXPECT_NEAR(imu->orientation->w(), std::cos(M_PI / 8), 1e-7);
  EXPECT_NEAR(imu->orientation->z(), std::sin(M_PI / 8), 1e-7);
  EXPECT_EQ(imu->orientation_accuracy, 3);
  EXPECT_EQ(src->metrics().at("imu_samples"), 2);
}

TEST(DatasetsIlcImu, AnImuLineWithThreeNumbersWhereFourAreExpectedNamesFileAndLine) {
  TempDir dir;
  const std::string folder =
      one_walk(dir, imu_lines("1500") + "1520\tTYPE_GYROSCOPE\t0.01\t0.02\t0.03\n");
  const std::string msg = error_for(folder);
  EXPECT_NE(msg.find("w.txt:6"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expected 6 fields (t_ms, TYPE_GYROSCOPE"), std::string::npos) << msg;
  EXPECT_NE(msg.find("found 5"), std::string::npos) << msg;
}

TEST(DatasetsIlcImu, ARotationVectorLongerThanOneNamesTheLine) {
  TempDir dir;
  const std::string folder = one_walk(dir, "1500\tTYPE_ROTATION_VECTOR\t0.9\t0.9\t0\t3\n");
  const std::string msg = error_for(folder);
  EXPECT_NE(msg.find("w.txt:3"), std::string::npos) << msg;
  EXPECT_NE(msg.find("unit quaternion"), std::string::npos) << msg;
}

// Found by fuzz_dataset_readers: an accuracy far outside int's range was cast to int (UB).
TEST(DatasetsIlcImu, AnAccuracyThatIsNoAndroidSensorStatusNamesTheLine) {
  TempDir dir;
  for (const char* accuracy : {"8.5e15", "7", "2.5"}) {
    const std::string folder = one_walk(
        dir, std::string("1500\tTYPE_ROTATION_VECTOR\t0.1\t0.1\t0\t") + accuracy + "\n");
    const std::string msg = error_for(folder);
    EXPECT_NE(msg.find("w.txt:3"), std::string::npos) << accuracy << ": " << msg;
    EXPECT_NE(msg.find("accuracy"), std::string::npos) << accuracy << ": " << msg;
  }
}

TEST(DatasetsIlcImu, ImuTimeGoingBackwardsNamesTheLine) {
  TempDir dir;
  const std::string folder = one_walk(dir, imu_lines("1500") + imu_lines("1400"));
  const std::string msg = error_for(folder);
  EXPECT_NE(msg.find("w.txt:6"), std::string::npos) << msg;
  EXPECT_NE(msg.find("time goes backwards"), std::string::npos) << msg;
}

TEST(DatasetsIlcImu, OnlyTheImuWithinTheWaypointsAndOfTheChosenWalks) {
  TempDir dir;
  std::filesystem::create_directories(dir.file("walks"));
  const std::string body = imu_lines("500") + "1000\tTYPE_WAYPOINT\t0\t0\n" + imu_lines("1500") +
                           wifi_line("2000", "aa:bb", "-50") + "3000\tTYPE_WAYPOINT\t10\t20\n" +
                           imu_lines("3500");
  dir.write("walks/a.txt", body);
  dir.write("walks/b.txt", body);
  const std::string folder = dir.file("walks");
  auto all = make_source("ilc", "path: " + folder + "\ntest_walks: [1]\n");
  EXPECT_EQ(count_stream(drain(*all.source), "imu"), 2u);  // 1500 ms of each walk
  auto test = make_source("ilc", "path: " + folder + "\ntest_walks: [1]\nimu: test\n");
  EXPECT_EQ(count_stream(drain(*test.source), "imu"), 1u);
  auto none = make_source("ilc", "path: " + folder + "\nimu: none\n");
  EXPECT_EQ(count_stream(drain(*none.source), "imu"), 0u);
  auto wp = make_source("ilc", "path: " + folder + "\ntest_walks: [1]\nwaypoint_stream: true\n");
  const auto s = drain(*wp.source);
  expect_time_order(s);
  EXPECT_EQ(count_stream(s, "waypoint"), 2u);
}

TEST(DatasetsIlcImu, RealDenseFloorHasImuInEveryWalk) {
  WISP_REQUIRE_DATA(dir, kIlcImu);
  auto src = make_source("ilc", "path: " + dir + "\n");
  const auto m = src->metrics();
  EXPECT_EQ(m.at("walks"), 102);
  EXPECT_EQ(m.at("walks_without_imu"), 0);
  EXPECT_GT(m.at("imu_samples"), 100000);  // ~50 Hz over ~50 min of walking
  const auto samples = drain(*src.source);
  expect_time_order(samples);
  size_t complete = 0, imu = 0;
  for (const auto& s : samples)
    if (const auto* i = s.as<ImuSample>()) {
      ++imu;
      complete += i->accelerometer && i->gyroscope && i->orientation;
    }
  EXPECT_EQ(imu, size_t(m.at("imu_samples")));
  EXPECT_EQ(complete, imu);  // the three sensors share their times in these files
}

}  // namespace
}  // namespace wisp::test
