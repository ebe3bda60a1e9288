#pragma once
// Reading ROS 1 bags (rosbag_storage, no master needed). Every failure is a DataError that
// names the bag file: not a bag, truncated, unindexed, a topic that is not there (listing the
// topics that are), a message of another type.
#include <functional>
#include <string>
#include <vector>

#include <rosbag/bag.h>
#include <rosbag/message_instance.h>

#include "wisp/estimate.hpp"

namespace wisp::ros1 {

/// "groundtruth" and "/groundtruth" name the same topic.
std::string normalise_topic(const std::string& topic);

struct BagTopic {
  std::string topic;     ///< as recorded
  std::string datatype;  ///< e.g. "geometry_msgs/PoseStamped"
  size_t messages = 0;
};

/// Opens `file` for reading; DataError naming it when it is not a readable bag.
void open_bag(rosbag::Bag& bag, const std::string& file);
/// The topics of an open bag, in name order.
std::vector<BagTopic> bag_topics(const rosbag::Bag& bag);

/// Calls `visit` for every message on `topics` (normalised names) in record-time order.
/// Exceptions rosbag throws while reading (a truncated chunk, a message that does not
/// deserialise) become DataErrors naming the file and topic; a DataError from `visit` gets
/// the file prepended.
void for_each_message(rosbag::Bag& bag, const std::string& file,
                      const std::vector<std::string>& topics,
                      const std::function<void(const rosbag::MessageInstance&)>& visit);

/// The poses on `topic` of bag `file`, by header stamp, sorted by time: geometry_msgs/
/// PoseStamped, PoseWithCovarianceStamped, TransformStamped or nav_msgs/Odometry (as evo
/// reads them). For `wisp eval --format bag`.
Trajectory read_bag_trajectory(const std::string& file, const std::string& topic);

}  // namespace wisp::ros1
