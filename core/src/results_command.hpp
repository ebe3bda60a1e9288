#pragma once
// `wisp results FILE...`: the statistics of several evaluations side by side, as evo_res
// does: files written by `wisp eval --save_results` (or its --json) and runs' metrics.json.
#include <ostream>
#include <string>
#include <vector>

namespace wisp {

/// Runs `wisp results` with `args` (the words after "wisp results"). A markdown table (or
/// JSON with --json) goes to `out`, messages (prefixed "wisp results: ") to `err`. Returns 0,
/// kExitUsage for a bad command line or kExitInputData for a missing or unreadable file.
int run_results_command(const std::vector<std::string>& args, std::ostream& out,
                        std::ostream& err);

}  // namespace wisp
