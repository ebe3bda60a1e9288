#pragma once
// The subcommands of the `wisp` command, in the library so tests can run them in-process.
// Each returns an exit code (wisp/error.hpp) and may throw wisp::Error.
#include <iosfwd>
#include <string>
#include <vector>

namespace wisp {

/// Takes the value of `flag` at args[i], given as "--flag value" (advancing i) or
/// "--flag=value"; false when args[i] is another argument. A missing value is a ConfigError
/// naming `command` and the flag.
bool take_flag_value(const std::vector<std::string>& args, size_t& i, const std::string& flag,
                     std::string& value, const std::string& command);

/// Takes `--plugin-path DIR` at args[i] (advancing i): DIR goes first on $WISP_PLUGIN_PATH, so
/// every plugin lookup of this process and of the runs it starts (threads, Slurm tasks) sees
/// it. A DIR that is not a folder is a ConfigError naming `command`.
bool take_plugin_path(const std::vector<std::string>& args, size_t& i, const std::string& command);

/// wisp run CONFIG [--set k=v]... [--output DIR] [--force] [--plugin-path DIR]... [--quiet]
int run_command(const std::vector<std::string>& args, const std::string& command_line,
                std::ostream& out, std::ostream& err);
/// wisp eval ... (see eval_command.hpp)
int eval_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
/// wisp plugins [--json] [--plugin-path DIR]...
int plugins_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);
/// wisp config explain PLUGIN | wisp config show CONFIG [--set k=v]...
int config_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace wisp
