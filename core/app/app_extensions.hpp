#pragma once
// What the `wisp` command can do beyond libwisp_core, chosen at link time (no #ifdef): the
// build links exactly one definition of app_extensions() into the executable, either
// plugins/ros_bridge/app/ros_extensions.cpp (WISP_WITH_ROS=ON) or no_extensions.cpp here.
#include <functional>
#include <iosfwd>
#include <string>
#include <vector>

#include "eval_command.hpp"

namespace wisp {

/// A subcommand the core does not have (e.g. `wisp stream`).
struct ExtraCommand {
  std::string name;
  std::string usage;  ///< lines for `wisp --help`, already indented
  std::function<int(const std::vector<std::string>& args, std::ostream& out, std::ostream& err)>
      run;
};

struct AppExtensions {
  EvalFormats eval_formats;           ///< e.g. `wisp eval --format bag`
  std::vector<ExtraCommand> commands;
};

AppExtensions app_extensions();

}  // namespace wisp
