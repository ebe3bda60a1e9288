#pragma once
// One roscpp node per process (roscpp's own rule): the first plugin or command that needs ROS
// initialises it, without a SIGINT handler (the wisp command owns the process) and with the
// master URI and IP from the environment (ROS_MASTER_URI, ROS_IP / ROS_HOSTNAME).
#include <string>

namespace wisp::ros1 {

/// Initialises the process's node as `name` (later calls keep the first name) and waits up to
/// `master_timeout_s` for the master; a DataError naming ROS_MASTER_URI when none answers.
void ensure_node(const std::string& name, double master_timeout_s);

}  // namespace wisp::ros1
