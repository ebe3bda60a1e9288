// The shipped rviz view shows the topics ros_publisher publishes by default: the topic names in
// plugins/ros_bridge/wisp.rviz are the defaults of ros_publisher's options, read from the struct
// that declares them (the plugin itself is built only with ROS).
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
  const std::string options = read(dir + "ros_bridge_options.hpp");
  const size_t from = options.find("struct RosPublisherOptions {");
  ASSERT_NE(from, std::string::npos);
  const std::string publisher = options.substr(from, options.find("};", from) - from);
  for (const char* key : {"pose_topic", "path_topic", "map_topic"}) {
    // std::string pose_topic = "/wisp/pose";
    const std::string decl = std::string("std::string ") + key + " = \"";
    const size_t at = publisher.find(decl);
    ASSERT_NE(at, std::string::npos) << key;
    const size_t start = at + decl.size();
    const std::string topic = publisher.substr(start, publisher.find('"', start) - start);
    EXPECT_TRUE(topics.count(topic)) << key << " default " << topic << " is not in wisp.rviz";
  }
  EXPECT_EQ(rviz["Visualization Manager"]["Global Options"]["Fixed Frame"].as<std::string>(),
            "map");
  EXPECT_NE(publisher.find("std::string map_frame = \"map\";"), std::string::npos);
}

}  // namespace
