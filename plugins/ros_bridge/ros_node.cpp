#include "ros_node.hpp"

#include <ros/master.h>
#include <ros/ros.h>

#include <chrono>
#include <cstdlib>
#include <thread>

#include "wisp/error.hpp"

namespace wisp::ros1 {

void ensure_node(const std::string& name, double master_timeout_s) {
  if (!ros::isInitialized()) {
    ros::M_string remappings;
    ros::init(remappings, name, ros::init_options::NoSigintHandler);
  }
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(master_timeout_s);
  while (!ros::master::check()) {
    if (std::chrono::steady_clock::now() >= deadline) {
      const char* uri = std::getenv("ROS_MASTER_URI");
      throw DataError("no ROS master answers at " + std::string(uri ? uri : "(ROS_MASTER_URI unset)") +
                      " after " + std::to_string(master_timeout_s) +
                      " s; start one (rosmaster --core -p PORT) or set ROS_MASTER_URI");
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  if (!ros::isStarted()) ros::start();
}

}  // namespace wisp::ros1
