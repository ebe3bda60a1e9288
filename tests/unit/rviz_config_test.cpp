// The shipped rviz view shows the topics ros_publisher publishes by default: the topic names in
// plugins/ros_bridge/wisp.rviz are the defaults of ros_publisher's schema, read from its source
// (the plugin itself is built only with ROS).
#include <gtest/gtest.h>

#include <fstream>
#include <set>
#include <sstream>

#include <yaml-cpp/yaml.h>

namespace {

std::string read(const std::string& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(RvizConfig, ShowsEveryTopicRosPublisherPublishesByDefaultInItsFrame) {
  const std::string dir = std::string(WISP_SOURCE_DIR) + "/plugins/ros_bridge/";
  const YAML::Node rviz = YAML::LoadFile(dir + "wisp.rviz");
  std::set<std::string> topics;
  for (const auto& d : rviz["Visualization Manager"]["Displays"])
    for (const char* key : {"Topic", "Marker Topic"})
      if (d[key]) topics.insert(d[key].as<std::string>());
  const std::string publisher = read(dir + "ros_publisher.cpp");
  for (const char* key : {"pose_topic", "path_topic", "map_topic"}) {
    // s.add("pose_topic", ValueType::kString, "/wisp/pose", ...
    const size_t at = publisher.find(std::string("\"") + key + "\", ValueType::kString, \"");
    ASSERT_NE(at, std::string::npos) << key;
    const size_t start = publisher.find(", \"", at + std::string(key).size() + 2) + 3;
    const std::string topic = publisher.substr(start, publisher.find('"', start) - start);
    EXPECT_TRUE(topics.count(topic)) << key << " default " << topic << " is not in wisp.rviz";
  }
  EXPECT_EQ(rviz["Visualization Manager"]["Global Options"]["Fixed Frame"].as<std::string>(),
            "map");
  EXPECT_NE(publisher.find("\"map_frame\", ValueType::kString, \"map\""), std::string::npos);
}

}  // namespace
