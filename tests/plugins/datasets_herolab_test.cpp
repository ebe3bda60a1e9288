// The herolab source: the seven real logs, antennas as pseudo-APs, odometry, the AP landmark,
// and a DataError naming file:line for bad logs.
#include <cmath>

#include "datasets_support.hpp"

namespace wisp::test {
namespace {

const char* const kHerolab = "wifi/herolab-robot";
const char* const kHeader =
    "temp_step  temp_sec  temp_nsec  robot_pos_x  robot_pos_y  robot_w_x  robot_w_y  robot_w_z  "
    "robot_w_w  theta_p  UL_level  UR_level  LL_level  LR_level C_level UL_level_a  UR_level_a  "
    "LL_level_a  LR_level_a C_level_a Feedback\n";

std::string row(int step, int sec, int nsec, double x, const std::string& raw = "-35 -31 -51 -53 -50") {
  return std::to_string(step) + " " + std::to_string(sec) + " " + std::to_string(nsec) + " " +
         std::to_string(x) + " 0 0 0 0 1 0 87 97 44 41 38 " + raw + " 0 0 0\n";
}

TEST(DatasetsHerolab, RealLogsYieldFiveAntennasAndTheAp) {
  WISP_REQUIRE_DATA(dir, kHerolab);
  const size_t rows[7] = {1689, 6640, 1561, 3228, 2722, 351, 371};
  for (int d = 1; d <= 7; ++d) {
    auto src = make_source("herolab", "file: " + dir + "/Dataset" + std::to_string(d) + ".datalog\n");
    const auto m = src->metrics();
    EXPECT_EQ(m.at("rows"), rows[d - 1]) << "Dataset" << d;
    const auto samples = drain(*src.source);
    expect_time_order(samples);
    EXPECT_EQ(count_stream(samples, "odom"), rows[d - 1]);
    EXPECT_EQ(count_stream(samples, "wifi"), m.at("scans"));
    EXPECT_EQ(count_stream(samples, "groundtruth"), m.at("scans"));
    EXPECT_EQ(count_stream(samples, "survey_pose"), m.at("scans"));
  }
  auto src = make_source("herolab", "file: " + dir + "/Dataset1.datalog\n");
  const auto aps = src->groundtruth_landmarks();
  ASSERT_EQ(aps.size(), 5u);
  EXPECT_EQ(aps[0].id, "herolab:ant1");
  EXPECT_EQ(aps[4].position, Eigen::Vector3d(9, 0, 0));
  const auto samples = drain(*src.source);
  EXPECT_NEAR(samples[0].t, 1423746224.748807021, 1e-6);
  const WifiScan* scan = nullptr;
  for (const auto& s : samples)
    if ((scan = s.as<WifiScan>())) break;
  ASSERT_TRUE(scan);
  ASSERT_EQ(scan->readings.size(), 5u);
  EXPECT_EQ(scan->readings[0].bssid, "herolab:ant1");
  EXPECT_EQ(scan->readings[0].rssi_dbm, -35);
}

TEST(DatasetsHerolab, OdometryIsTheTruthWithoutNoiseAndDriftsWithIt) {
  TempDir dir;
  const std::string f = dir.write("d.datalog", std::string(kHeader) + row(1, 10, 0, 0) +
                                                   row(2, 10, 500000000, 1) + row(3, 11, 0, 2));
  auto exact = drain(*make_source("herolab", "file: " + f + "\nrole: map\n").source);
  double last_x = -1;
  for (const auto& s : exact)
    if (const auto* o = s.as<OdometrySample>()) last_x = o->pose.t.x();
  EXPECT_NEAR(last_x, 2.0, 1e-12);
  EXPECT_EQ(count_stream(exact, "groundtruth"), 0u);
  const std::string noisy = "file: " + f + "\nodom: {noise_trans: 0.1}\n";
  auto a = drain(*make_source("herolab", noisy).source);
  auto b = drain(*make_source("herolab", noisy).source);
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].as<OdometrySample>())
      EXPECT_EQ(a[i].as<OdometrySample>()->pose.t, b[i].as<OdometrySample>()->pose.t);  // seeded
}

TEST(DatasetsHerolab, FilteredLevelsAndAntennaSelection) {
  TempDir dir;
  const std::string f = dir.write("d.datalog", std::string(kHeader) + row(1, 10, 0, 0));
  auto src = make_source("herolab", "file: " + f + "\nrssi: filtered\nantennas: [5]\n");
  const auto samples = drain(*src.source);
  const WifiScan* scan = nullptr;
  for (const auto& s : samples)
    if (!scan) scan = s.as<WifiScan>();
  ASSERT_TRUE(scan);
  ASSERT_EQ(scan->readings.size(), 1u);
  EXPECT_EQ(scan->readings[0].bssid, "herolab:ant5");
  EXPECT_NEAR(scan->readings[0].rssi_dbm, -70.55 + 0.4225 * 38, 1e-9);
  EXPECT_EQ(src->groundtruth_landmarks().size(), 1u);
}

TEST(DatasetsHerolab, ImplausibleRawRssiIsDropped) {
  TempDir dir;
  const std::string f =
      dir.write("d.datalog", std::string(kHeader) + row(1, 10, 0, 0, "102 -31 -124 -53 -50"));
  auto src = make_source("herolab", "file: " + f + "\n");
  EXPECT_EQ(src->metrics().at("dropped.readings_rssi_out_of_range"), 2);
  EXPECT_EQ(src->metrics().at("readings"), 3);
}

TEST(DatasetsHerolab, MalformedInputNamesFileAndLine) {
  TempDir dir;
  auto error_for = [&](const std::string& name, const std::string& text) {
    const std::string path = dir.write(name, text);
    return data_error_of([&] { make_source("herolab", "file: " + path + "\n"); });
  };
  std::string msg = error_for("a.datalog", std::string(kHeader) + row(1, 10, 0, 0) + "2 10 5000 0.1 0");
  EXPECT_NE(msg.find("a.datalog:3: expected 20 fields"), std::string::npos) << msg;
  msg = error_for("b.datalog", std::string(kHeader) + "1 10 0 zero 0 0 0 0 1 0 1 1 1 1 1 -1 -1 -1 -1 -1\n");
  EXPECT_NE(msg.find("b.datalog:2: column 4 (robot_pos_x): expected a number, found 'zero'"),
            std::string::npos) << msg;
  msg = error_for("c.datalog", std::string(kHeader) + row(1, 11, 0, 0) + row(2, 10, 0, 0));
  EXPECT_NE(msg.find("c.datalog:3: columns 2-3 (temp_sec, temp_nsec): time goes backwards"),
            std::string::npos) << msg;
  msg = error_for("d.datalog", "");
  EXPECT_NE(msg.find("d.datalog: empty file"), std::string::npos) << msg;
  msg = error_for("e.datalog", row(1, 10, 0, 0));
  EXPECT_NE(msg.find("e.datalog:1: expected the header line"), std::string::npos) << msg;
}

}  // namespace
}  // namespace wisp::test
