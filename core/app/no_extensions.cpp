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
       [](const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
         for (const auto& a : args)
           if (a == "-h" || a == "--help") {
             out << "usage: wisp stream CONFIG [--color jpeg|png|raw] [--depth rvl|png|raw] ...\n"
                    "  the robot side of remote SLAM over ROS 1; this wisp was built without\n"
                    "  ROS (configure with -DWISP_WITH_ROS=ON, or ./setup.sh --with-ros)\n";
             return static_cast<int>(kExitOk);
           }
         err << "wisp stream: needs the ROS bridge, and this wisp was built without ROS "
                "(configure with -DWISP_WITH_ROS=ON, or run ./setup.sh --with-ros)\n";
         return static_cast<int>(kExitUsage);
       }});
  return e;
}

}  // namespace wisp
