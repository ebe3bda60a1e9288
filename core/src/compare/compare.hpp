#pragma once
// `wisp compare`: the same experiment under several variants (sets of overrides: another
// backend, another threshold) and seeds, every run on identical input, in parallel, with
// tables and overlaid plots of the outcome.
#include <iosfwd>
#include <string>
#include <vector>

#include "outputs/write_outputs.hpp"
#include "run_record.hpp"

namespace wisp {

/// One variant: a name and the --set style overrides that define it.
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
  int jobs = 0;                  ///< parallel runs; 0: the machine's cores
};

/// Loads and validates a compare file (its keys: `wisp config explain compare`).
CompareSpec load_compare_spec(const std::string& path, const std::vector<std::string>& overrides);
Schema compare_schema();

/// One finished run of the grid.
struct CompareRun {
  size_t variant = 0;
  int64_t seed = 0;
  RunRecord record;
  OutputSummary summary;
};

/// Runs every variant × seed (configs validated first, all of them, before any work) and
/// returns the runs ordered by (variant, seed), whatever order the threads finished in.
std::vector<CompareRun> run_compare(const CompareSpec& spec, std::ostream& log, bool quiet);

/// Writes compare.md, compare.json, trajectories.svg, error.svg and error_cdf.svg.
void write_compare_report(const CompareSpec& spec, const std::vector<CompareRun>& runs);

/// wisp compare CONFIG [--set k=v]... [--output DIR] [--jobs N] [--quiet]
int compare_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace wisp
