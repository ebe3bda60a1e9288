#pragma once
// `wisp eval`: trajectory evaluation from the command line (ATE, optionally RPE), as a table
// or JSON. Kept out of the public headers: only the `wisp` command and the tests call it.
#include <functional>
#include <ostream>
#include <string>
#include <vector>

#include "wisp/estimate.hpp"

namespace wisp {

/// Trajectory formats that live outside libwisp_core: the ROS bridge supplies `bag` (the poses
/// of one topic of a ROS 1 bag) when wisp is built with it. An empty reader means "not built":
/// `--format bag` is then a usage error that says how to build it.
struct EvalFormats {
  std::function<Trajectory(const std::string& file, const std::string& topic)> bag;
};

/// Runs `wisp eval` with `args` (the words after "wisp eval"). Results go to `out`, messages
/// (prefixed "wisp eval: ") to `err`. Returns 0, kExitUsage for a bad command line or
/// kExitInputData for a missing or malformed trajectory file (see wisp/error.hpp).
int run_eval_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err,
                     const EvalFormats& formats = {});

}  // namespace wisp
