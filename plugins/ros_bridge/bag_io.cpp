#include "bag_io.hpp"

#include <geometry_msgs/PoseStamped.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/Odometry.h>
#include <rosbag/view.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "ros_messages.hpp"
#include "wisp/error.hpp"

namespace wisp::ros1 {

std::string normalise_topic(const std::string& topic) {
  size_t i = 0;
  while (i < topic.size() && topic[i] == '/') ++i;
  return topic.substr(i);
}

void open_bag(rosbag::Bag& bag, const std::string& file) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec))
    throw DataError(file + ": ROS bag not found" +
                    (std::filesystem::exists(file, ec) ? " (not a regular file)" : ""));
  try {
    bag.open(file, rosbag::bagmode::Read);
  } catch (const std::exception& e) {
    throw DataError(file + ": not a readable ROS 1 bag (" + e.what() + ")");
  }
}

std::vector<BagTopic> bag_topics(const rosbag::Bag& bag) {
  std::map<std::string, BagTopic> by_name;
  rosbag::View view(bag);
  for (const rosbag::ConnectionInfo* c : view.getConnections()) {
    BagTopic& t = by_name[c->topic];
    t.topic = c->topic;
    t.datatype = c->datatype;
  }
  for (auto& [name, t] : by_name) {
    rosbag::View one(bag, rosbag::TopicQuery(name));
    t.messages = one.size();
  }
  std::vector<BagTopic> out;
  for (auto& [name, t] : by_name) out.push_back(t);
  return out;
}

void for_each_message(rosbag::Bag& bag, const std::string& file,
                      const std::vector<std::string>& topics,
                      const std::function<void(const rosbag::MessageInstance&)>& visit) {
  std::vector<std::string> wanted;
  for (const auto& t : topics) wanted.push_back(normalise_topic(t));
  std::string topic = "?";
  try {
    rosbag::View view(bag, [&](const rosbag::ConnectionInfo* c) {
      return std::find(wanted.begin(), wanted.end(), normalise_topic(c->topic)) != wanted.end();
    });
    for (const rosbag::MessageInstance& m : view) {
      topic = m.getTopic();
      visit(m);
    }
  } catch (const DataError& e) {
    throw DataError(file + ": " + e.what());
  } catch (const Error&) {
    throw;
  } catch (const std::exception& e) {
    throw DataError(file + ": topic " + topic + ": unreadable message (" + e.what() +
                    "); the bag may be truncated or corrupt");
  }
}

namespace {

std::string topic_list(const std::vector<BagTopic>& topics) {
  std::string s;
  for (const auto& t : topics)
    s += (s.empty() ? "" : ", ") + t.topic + " (" + t.datatype + ", " +
         std::to_string(t.messages) + ")";
  return s.empty() ? "none" : s;
}

}  // namespace

Trajectory read_bag_trajectory(const std::string& file, const std::string& topic) {
  rosbag::Bag bag;
  open_bag(bag, file);
  std::vector<BagTopic> topics;
  try {
    topics = bag_topics(bag);
  } catch (const std::exception& e) {
    throw DataError(file + ": unreadable bag index (" + e.what() + ")");
  }
  const std::string want = normalise_topic(topic);
  const BagTopic* found = nullptr;
  for (const auto& t : topics)
    if (normalise_topic(t.topic) == want) found = &t;
  if (!found)
    throw DataError(file + ": no topic '" + topic + "'; the bag has: " + topic_list(topics));
  Trajectory out;
  const std::string type = found->datatype;
  for_each_message(bag, file, {topic}, [&](const rosbag::MessageInstance& m) {
    const std::string where = "topic " + m.getTopic() + " message " + std::to_string(out.size());
    StampedPose p;
    if (auto ps = m.instantiate<geometry_msgs::PoseStamped>()) {
      p = {to_seconds(ps->header.stamp), from_pose_msg(ps->pose, where)};
    } else if (auto pc = m.instantiate<geometry_msgs::PoseWithCovarianceStamped>()) {
      p = {to_seconds(pc->header.stamp), from_pose_msg(pc->pose.pose, where)};
    } else if (auto od = m.instantiate<nav_msgs::Odometry>()) {
      p = {to_seconds(od->header.stamp), from_pose_msg(od->pose.pose, where)};
    } else if (auto tf = m.instantiate<geometry_msgs::TransformStamped>()) {
      geometry_msgs::Pose pose;
      pose.position.x = tf->transform.translation.x;
      pose.position.y = tf->transform.translation.y;
      pose.position.z = tf->transform.translation.z;
      pose.orientation = tf->transform.rotation;
      p = {to_seconds(tf->header.stamp), from_pose_msg(pose, where)};
    } else {
      throw DataError("topic " + m.getTopic() + ": expected geometry_msgs/PoseStamped, "
                      "PoseWithCovarianceStamped, TransformStamped or nav_msgs/Odometry, found " +
                      m.getDataType());
    }
    out.push_back(p);
  });
  if (out.empty()) throw DataError(file + ": topic '" + topic + "' holds no messages");
  std::stable_sort(out.begin(), out.end(),
                   [](const StampedPose& a, const StampedPose& b) { return a.t < b.t; });
  return out;
}

}  // namespace wisp::ros1
