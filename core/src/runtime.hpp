#pragma once
// A run: one YAML file's worth of plugins, the time-ordered stream of samples through them,
// and the record of what came out. A run is an object; nothing in it is global.
#include <iosfwd>
#include <memory>
#include <string>
#include <vector>

#include "run_record.hpp"
#include "run_settings.hpp"
#include "wisp/config.hpp"

namespace wisp {

struct RunOptions {
  std::string config_path;
  std::vector<std::string> overrides;  ///< "a.b.c=value", applied in order after loading
  std::string output_dir;              ///< empty: the config's run.output, else out/<run.name>
  /// Replace an output folder that holds a previous run (`--force`). Without it a folder given
  /// as output_dir must be new or empty, and a default one that holds a run becomes
  /// "<dir>-2", "<dir>-3", ... (choose_output_folder).
  bool replace_output = false;
  bool quiet = false;                  ///< no progress output
  std::string command_line;            ///< for provenance
};

/// Loads, overrides and validates a run configuration: the top level against run_schema().
/// Plugin sections are validated when the Run loads the plugins.
std::shared_ptr<ConfigNode> load_run_config(const std::string& path,
                                            const std::vector<std::string>& overrides);

/// The run file's `plugin_path:` folders, each relative one resolved against the file that
/// wrote it (an included file's folder for its own entries).
std::vector<std::string> plugin_paths(const ConfigNode& root);

class Run {
 public:
  /// Loads the config and every plugin, validates every section against its plugin's schema
  /// and creates the instances: all config and plugin errors surface here, before any work.
  explicit Run(const RunOptions& options);
  ~Run();
  Run(const Run&) = delete;
  Run& operator=(const Run&) = delete;

  /// Streams every sample through the sensors into the estimator; returns what came out.
  /// `log` receives progress and log lines.
  RunRecord execute(std::ostream& log);

  /// Where outputs go: RunOptions::output_dir, or run.output.
  const std::string& output_dir() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace wisp
