// The `wisp` command built without the ROS bridge: `wisp eval --format bag` (an empty reader)
// and `wisp stream` say how to get them instead of "unknown".
#include <ostream>

#include "app_extensions.hpp"
#include "wisp/error.hpp"

namespace wisp {

AppExtensions app_extensions() {
  AppExtensions e;
  e.commands.push_back(
      {"stream",
       "  stream CONFIG ...      (ROS bridge: not built; configure with -DWISP_WITH_ROS=ON)\n",
       [](const std::vector<std::string>&, std::ostream&, std::ostream& err) {
         err << "wisp stream: needs the ROS bridge, and this wisp was built without ROS "
                "(configure with -DWISP_WITH_ROS=ON, or run ./setup.sh --with-ros)\n";
         return static_cast<int>(kExitUsage);
       }});
  return e;
}

}  // namespace wisp
