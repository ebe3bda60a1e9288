// The `wisp` command built with the ROS bridge: `wisp eval --format bag` and `wisp stream`.
#include "app_extensions.hpp"
#include "bag_io.hpp"
#include "stream_command.hpp"

namespace wisp {

AppExtensions app_extensions() {
  AppExtensions e;
  e.eval_formats.bag = &ros1::read_bag_trajectory;
  e.commands.push_back({"stream", ros1::kStreamUsageLine, &ros1::stream_command});
  return e;
}

}  // namespace wisp
