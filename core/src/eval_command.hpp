#pragma once
// `wisp eval`: trajectory evaluation from the command line (ATE, optionally RPE), as a table
// or JSON. Kept out of the public headers: only the `wisp` command and the tests call it.
#include <ostream>
#include <string>
#include <vector>

namespace wisp {

/// Runs `wisp eval` with `args` (the words after "wisp eval"). Results go to `out`, messages
/// (prefixed "wisp eval: ") to `err`. Returns 0, kExitUsage for a bad command line or
/// kExitInputData for a missing or malformed trajectory file (see wisp/error.hpp).
int run_eval_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace wisp
