#pragma once
// `wisp compare`: the same experiment under several variants (sets of overrides: another
// backend, another threshold) and seeds, every run on identical input, with tables and
// overlaid plots of the outcome. The grid runs in threads of this process (the default) or as
// a Slurm job array (compare/slurm_executor.hpp); the report is always collected from the runs'
// folders, so both give the same compare.json.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include "runtime.hpp"
#include "wisp/config.hpp"

namespace wisp {

/// One variant: a name (also its folder's name) and the --set style overrides that define it.
struct CompareVariant {
  std::string name;
  std::vector<std::string> overrides;
};

/// A compare file, resolved.
struct CompareSpec {
  std::string file;              ///< the compare YAML
  std::string base_config;       ///< the run config every variant starts from (absolute)
  std::vector<CompareVariant> variants;
  std::vector<int64_t> seeds;
  std::string output_dir;
  /// Where the compare was started: --set paths of the runs resolve against it.
  std::string working_directory;
  int jobs = 0;                  ///< parallel runs; 0: the machine's cores
};

/// Loads and validates a compare file (its keys: `wisp config explain compare`).
CompareSpec load_compare_spec(const std::string& path, const std::vector<std::string>& overrides);
Schema compare_schema();

/// One (variant, seed) cell of the grid and the `wisp run` that fills it.
struct CompareTask {
  size_t index = 0;    ///< position in the grid, variant-major (also the Slurm array index)
  size_t variant = 0;
  int64_t seed = 0;
  RunOptions run;      ///< config, overrides (the variant's, then run.seed), output folder
};

/// The grid's tasks ordered by (variant, seed).
std::vector<CompareTask> compare_tasks(const CompareSpec& spec);

/// Loads every task's config and plugins (all of them, before any work) as the executors do
/// first; a ConfigError names the variant and seed of the first that fails.
void validate_compare_tasks(const std::vector<CompareTask>& tasks, const CompareSpec& spec);

/// Removes each task's metrics.json, a finished run's mark, before the tasks run again: a run
/// that then fails or is killed is never mistaken for the one before it.
void forget_previous_results(const std::vector<CompareTask>& tasks);

/// Runs every task in threads of this process and writes each run's folder. Throws the first
/// failed run's error (naming its variant and seed) after all runs have finished.
void run_compare_locally(const CompareSpec& spec, std::ostream& log, bool quiet);

/// Writes compare.md, compare.json, trajectories.svg, error.svg and error_cdf.svg from the
/// runs' folders; returns false when some run is missing (the tables then say which).
bool write_compare_report(const CompareSpec& spec);

/// wisp compare CONFIG [--set k=v]... [--output DIR] [--jobs N] [--executor local|slurm|print]
///              [--partition P] [--time T] [--cpus-per-task N] [--sbatch-arg ARG]... [--quiet]
/// wisp compare --collect DIR
int compare_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace wisp
