#pragma once
// `wisp compare --executor slurm|print`: the grid as one Slurm job array (a task a variant and
// seed, each the same `wisp run` the local executor makes) and a collect job that depends on
// it. The output folder must be on a filesystem every node shares: the tasks write their runs
// there and the collect job reads them back.
#include <string>
#include <vector>

#include "compare/compare.hpp"

namespace wisp {

/// The batch options of the array job; the collect job takes partition and sbatch_args only.
struct SlurmOptions {
  /// --partition; empty: the cluster's default partition.
  std::string partition;
  /// --time of each array task (Slurm's formats: "30", "1:00:00", "2-00:00:00"); empty: the
  /// partition's default.
  std::string time;
  /// --cpus-per-task of each array task; 0: not given (Slurm's default, one).
  int cpus_per_task = 0;
  /// Further `#SBATCH` lines, each one argument as sbatch takes it ("--mem=8G",
  /// "--account=lab"), applied to both jobs.
  std::vector<std::string> sbatch_args;
};

/// The scripts written into `<output>/slurm/`.
struct BatchScripts {
  std::string array_script;    ///< absolute path of array.sh
  std::string collect_script;  ///< absolute path of collect.sh
  size_t tasks = 0;
};

/// Writes compare_spec.json, `slurm/array.sh` (task i runs `wisp run` for task i of
/// compare_tasks(), logging to logs/task_<i>.log) and `slurm/collect.sh` (`wisp compare
/// --collect`). `wisp_executable` is the absolute path the nodes run.
BatchScripts write_batch_scripts(const CompareSpec& spec, const SlurmOptions& options,
                                 const std::string& wisp_executable);

/// Submits the array, then the collect job with `--dependency=afterany:<array>` so that the
/// report is written (marked incomplete) also when some tasks fail. Returns the two job ids.
/// Throws wisp::Error when sbatch cannot be run or refuses a job, with what it printed.
std::pair<std::string, std::string> submit_batch_scripts(const BatchScripts& scripts);

}  // namespace wisp
