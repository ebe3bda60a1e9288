#pragma once
// The subcommands of the `wisp` command, in the library so tests can run them in-process.
// Each returns an exit code (wisp/error.hpp) and may throw wisp::Error.
#include <iosfwd>
#include <string>
#include <vector>

namespace wisp {

/// wisp run CONFIG [--set k=v]... [--output DIR] [--quiet]
int run_command(const std::vector<std::string>& args, const std::string& command_line,
                std::ostream& out, std::ostream& err);
/// wisp eval ... (see eval_command.hpp)
int eval_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
/// wisp plugins [--json] [--plugin-path DIR]...
int plugins_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
/// wisp config explain PLUGIN | wisp config show CONFIG [--set k=v]...
int config_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace wisp
