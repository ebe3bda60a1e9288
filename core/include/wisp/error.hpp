#pragma once
// Error types of wisp. Each carries the process exit code the `wisp` command returns for it, so
// a script can tell a bad config from bad data from a broken plugin.
#include <stdexcept>
#include <string>

namespace wisp {

/// Exit codes of the `wisp` command.
enum ExitCode : int {
  kExitOk = 0,
  kExitFailure = 1,    ///< anything not covered below (a bug, an I/O failure on output)
  kExitUsage = 2,      ///< bad command line or invalid configuration
  kExitInputData = 3,  ///< malformed or missing input data (dataset files, encoded streams)
  kExitPluginLoad = 4, ///< a plugin that cannot be found, loaded or is of the wrong version/kind
  kExitIncomplete = 5, ///< a compare whose report was written without some of its runs
};

/// Base of every error wisp throws on purpose. what() is the full, user-facing message.
class Error : public std::runtime_error {
 public:
  Error(const std::string& message, int exit_code)
      : std::runtime_error(message), exit_code_(exit_code) {}
  ~Error() override;  // out of line: the vtable lives in core, not in a plugin (error.cpp)
  int exit_code() const { return exit_code_; }

 private:
  int exit_code_;
};

/// Invalid configuration or command line: names file:line:column, key path, expected and found.
class ConfigError : public Error {
 public:
  explicit ConfigError(const std::string& message) : Error(message, kExitUsage) {}
  ~ConfigError() override;
};

/// Malformed, truncated or missing input data: names the file and line or byte offset.
class DataError : public Error {
 public:
  explicit DataError(const std::string& message) : Error(message, kExitInputData) {}
  ~DataError() override;
};

/// A plugin that cannot be found or loaded, or is of the wrong kind or API version.
class PluginError : public Error {
 public:
  explicit PluginError(const std::string& message) : Error(message, kExitPluginLoad) {}
  ~PluginError() override;
};

}  // namespace wisp
