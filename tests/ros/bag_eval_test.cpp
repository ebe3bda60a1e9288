// `wisp eval --format bag` on the shared real bag (ROS_example.bag: groundtruth, ORB-SLAM,
// S-PTAM as geometry_msgs/PoseStamped), checked against an independent path: the test reads
// the topics itself with rosbag, writes TUM files and runs the TUM evaluation.
#include <geometry_msgs/PoseStamped.h>
#include <gtest/gtest.h>
#include <rosbag/bag.h>
#include <rosbag/view.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <nlohmann/json.hpp>

#include "wisp_cli.hpp"

namespace wisp::test {
namespace {

const std::string kBag = std::string(WISP_DATA_DIR) + "/ros/ROS_example.bag";

#define REQUIRE_BAG()                                                                  \
  if (!std::filesystem::exists(kBag))                                                  \
  GTEST_SKIP() << "the shared bag " << kBag << " is absent (shared/data/ros not laid out)"

// Writes one topic's PoseStamped messages as TUM lines, with every digit a double has.
size_t export_tum(const std::string& topic, const std::string& out) {
  rosbag::Bag bag(kBag, rosbag::bagmode::Read);
  rosbag::View view(bag, rosbag::TopicQuery(topic));
  std::ofstream f(out);
  f << std::setprecision(17);
  size_t n = 0;
  for (const rosbag::MessageInstance& m : view) {
    auto p = m.instantiate<geometry_msgs::PoseStamped>();
    if (!p) continue;
    const double t = p->header.stamp.sec + p->header.stamp.nsec * 1e-9;
    f << t << " " << p->pose.position.x << " " << p->pose.position.y << " "
      << p->pose.position.z << " " << p->pose.orientation.x << " " << p->pose.orientation.y
      << " " << p->pose.orientation.z << " " << p->pose.orientation.w << "\n";
    ++n;
  }
  return n;
}

nlohmann::json eval_json(const std::string& args) {
  const CliResult r = run_wisp("eval " + args + " --json");
  EXPECT_EQ(r.exit_code, 0) << r.output;
  return nlohmann::json::parse(r.output.substr(r.output.find('{')));
}

class BagEval : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(BagEval, AgreesExactlyWithTheTumExportOfTheSameTopics) {
  REQUIRE_BAG();
  const auto [est_topic, align] = GetParam();
  TempDir dir;
  ASSERT_EQ(export_tum("groundtruth", dir.file("gt.tum")), 12765u);
  const std::string stored = est_topic[0] == '/' ? est_topic + 1 : est_topic;  // as recorded
  ASSERT_GT(export_tum(stored, dir.file("est.tum")), 5000u);
  // The 0.02 s window these bounds were measured with; evo's default (0.01 s) must agree too.
  const auto bag = eval_json("--format bag --ref-topic groundtruth --est-topic " +
                             std::string(est_topic) + " --align " + align + " --t_max_diff 0.02 " +
                             kBag);
  const auto tum = eval_json("--format tum --ref " + dir.file("gt.tum") + " --est " +
                             dir.file("est.tum") + " --align " + align + " --t_max_diff 0.02");
  EXPECT_EQ(bag["matched"], tum["matched"]);
  const auto bag_default = eval_json("--format bag --ref-topic groundtruth --est-topic " +
                                     std::string(est_topic) + " --align " + align + " " + kBag);
  const auto tum_default = eval_json("--format tum --ref " + dir.file("gt.tum") + " --est " +
                                     dir.file("est.tum") + " --align " + align);
  EXPECT_EQ(bag_default["matched"], tum_default["matched"]);
  EXPECT_EQ(bag_default["ate"]["rmse"], tum_default["ate"]["rmse"]);
  for (const char* k : {"rmse", "mean", "median", "std", "min", "max", "count"})
    EXPECT_EQ(bag["ate"][k], tum["ate"][k]) << k;
  const double rmse = bag["ate"]["rmse"].get<double>();
  EXPECT_TRUE(std::isfinite(rmse));
  // A monocular-scale SLAM run on a ~740 s real trajectory: metres, not millimetres or km.
  EXPECT_GT(rmse, 0.05);
  EXPECT_LT(rmse, 50.0);
  EXPECT_GT(bag["matched"].get<int>(), 3000);
}

INSTANTIATE_TEST_SUITE_P(RealBag, BagEval,
                         ::testing::Values(std::make_pair("ORB-SLAM", "se3"),
                                           std::make_pair("ORB-SLAM", "sim3"),
                                           std::make_pair("/S-PTAM", "se3")),
                         [](const auto& info) {
                           std::string n = std::string(info.param.first) + "_" + info.param.second;
                           for (char& c : n)
                             if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
                           return n;
                         });

TEST(BagEvalErrors, AMissingTopicIsADataErrorListingTheTopics) {
  REQUIRE_BAG();
  const CliResult r = run_wisp("eval --format bag --ref-topic groundtruth --est-topic ORB " + kBag);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find("no topic 'ORB'"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("ORB-SLAM (geometry_msgs/PoseStamped, 8362)"), std::string::npos)
      << r.output;
}

TEST(BagEvalErrors, ATruncatedBagIsADataErrorNamingTheFile) {
  REQUIRE_BAG();
  TempDir dir;
  std::ifstream in(kBag, std::ios::binary);
  std::string head(200000, '\0');
  in.read(head.data(), head.size());
  dir.write("cut.bag", head);
  const CliResult r = run_wisp("eval --format bag --ref-topic groundtruth --est-topic ORB-SLAM " +
                               dir.file("cut.bag"));
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find(dir.file("cut.bag")), std::string::npos) << r.output;
}

TEST(BagEvalErrors, NotABagIsADataError) {
  TempDir dir;
  const std::string f = dir.write("text.bag", "#ROSBAG V2.0\nthis is not a bag at all\n");
  const CliResult r = run_wisp("eval --format bag --ref-topic a --est-topic b " + f);
  EXPECT_EQ(r.exit_code, 3) << r.output;
  EXPECT_NE(r.output.find(f + ": not a readable ROS 1 bag"), std::string::npos) << r.output;
}

TEST(BagEvalErrors, TopicsAreRequiredAndOnlyForBags) {
  EXPECT_EQ(run_wisp("eval --format bag --est-topic b x.bag").exit_code, 2);
  EXPECT_EQ(run_wisp("eval --format bag --ref-topic a x.bag").exit_code, 2);
  const CliResult r = run_wisp("eval --ref a.tum --est b.tum --ref-topic a");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("apply to --format bag only"), std::string::npos) << r.output;
}

}  // namespace
}  // namespace wisp::test
