#pragma once
// `wisp simulate CONFIG --output DIR [--set key=value]...`: runs the config's simulator
// source on its own (no sensors, no estimator) and has it write everything it yields to DIR
// in documented formats (see plugins/sim/README.md, "Export").
#include <iosfwd>
#include <string>
#include <vector>

namespace wisp {

/// `args` are the arguments after "simulate". Returns the process exit code; errors are thrown
/// as wisp::Error (the caller prints them), usage problems as ConfigError.
int simulate_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace wisp
