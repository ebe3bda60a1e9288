#include "compare/slurm_executor.hpp"

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>

#include "compare/compare_results.hpp"
#include "outputs/atomic_file.hpp"
#include "wisp/error.hpp"

namespace wisp {
namespace fs = std::filesystem;
namespace {

std::string shell_quoted(const std::string& s) {
  std::string out = "'";
  for (char c : s) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return out + "'";
}

std::string absolute(const std::string& path) { return fs::absolute(path).lexically_normal().string(); }

void header(std::ostringstream& sh, const std::string& job_name, const SlurmOptions& options) {
  sh << "#!/bin/bash\n"
     << "#SBATCH --job-name=" << job_name << "\n";
  if (!options.partition.empty()) sh << "#SBATCH --partition=" << options.partition << "\n";
  for (const auto& a : options.sbatch_args) sh << "#SBATCH " << a << "\n";
}

// Runs `command` through the shell, returning its exit status and what it printed.
std::pair<int, std::string> run_shell(const std::string& command) {
  std::string output;
  FILE* pipe = ::popen((command + " 2>&1").c_str(), "r");
  if (!pipe) return {-1, "cannot start a shell"};
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), pipe)) > 0) output.append(buf.data(), n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status), output};
}

std::string submit(const std::string& args, const std::string& what) {
  const auto [status, output] = run_shell("sbatch --parsable " + args);
  if (status == 127)
    throw Error("wisp compare: sbatch not found; --executor slurm runs where Slurm's client is "
                "installed (--executor print writes the scripts without submitting)",
                kExitFailure);
  std::string id = output.substr(0, output.find_first_of(";\n"));
  if (status != 0 || id.empty() || id.find_first_not_of("0123456789") != std::string::npos)
    throw Error("wisp compare: sbatch refused the " + what + " (exit " + std::to_string(status) +
                "): " + output,
                kExitFailure);
  return id;
}

}  // namespace

BatchScripts write_batch_scripts(const CompareSpec& given, const SlurmOptions& options,
                                 const std::string& wisp_executable) {
  CompareSpec spec = given;
  spec.output_dir = absolute(spec.output_dir);
  spec.base_config = absolute(spec.base_config);
  const std::vector<CompareTask> tasks = compare_tasks(spec);
  write_compare_spec(spec);
  const fs::path slurm_dir = fs::path(spec.output_dir) / "slurm";
  fs::create_directories(slurm_dir);
  fs::create_directories(fs::path(spec.output_dir) / "logs");
  const std::string job = "wisp-" + fs::path(spec.file).stem().string();

  std::ostringstream array;
  header(array, job, options);
  array << "#SBATCH --array=0-" << tasks.size() - 1 << "\n"
        << "#SBATCH --output=" << spec.output_dir << "/logs/task_%a.log\n";
  if (!options.time.empty()) array << "#SBATCH --time=" << options.time << "\n";
  if (options.cpus_per_task > 0) array << "#SBATCH --cpus-per-task=" << options.cpus_per_task << "\n";
  array << "# wisp compare " << spec.file << ": " << spec.variants.size() << " variant(s) x "
        << spec.seeds.size() << " seed(s), one array task each. Rerun one task alone with\n"
        << "# `sbatch --array=I " << (slurm_dir / "array.sh").string()
        << "`, or here with SLURM_ARRAY_TASK_ID=I bash " << (slurm_dir / "array.sh").string()
        << ",\n# then `wisp compare --collect " << spec.output_dir << "`.\n"
        << "set -euo pipefail\n"
        << "cd " << shell_quoted(spec.working_directory) << "\n";
  if (const char* plugins = std::getenv("WISP_PLUGIN_PATH"); plugins && *plugins)
    array << "export WISP_PLUGIN_PATH=" << shell_quoted(plugins) << "\n";
  array
        << "case \"${SLURM_ARRAY_TASK_ID:?set by Slurm, or by hand to rerun one task}\" in\n";
  for (const CompareTask& t : tasks) {
    array << "  " << t.index << ")  # " << spec.variants[t.variant].name << ", seed " << t.seed
          << "\n    out=" << shell_quoted(t.run.output_dir) << "\n    args=(" << shell_quoted(t.run.config_path);
    for (const auto& o : t.run.overrides) array << " --set " << shell_quoted(o);
    array << ") ;;\n";
  }
  array << "  *) echo \"array.sh: no task $SLURM_ARRAY_TASK_ID (0-" << tasks.size() - 1
        << ")\" >&2; exit 2 ;;\n"
        << "esac\n"
        << "# metrics.json marks a finished run: a killed task must not leave the last one's.\n"
        << "rm -f \"$out/metrics.json\"\n"
        << "exec " << shell_quoted(wisp_executable) << " run \"${args[@]}\" --output \"$out\" --force --quiet\n";

  std::ostringstream collect;
  header(collect, job + "-collect", options);
  collect << "#SBATCH --output=" << spec.output_dir << "/logs/collect.log\n"
          << "# Writes compare.md, compare.json and the plots from the runs' folders; exit 5 when\n"
          << "# some run is missing (the tables name it).\n"
          << "exec " << shell_quoted(wisp_executable) << " compare --collect " << shell_quoted(spec.output_dir)
          << "\n";

  BatchScripts scripts;
  scripts.array_script = (slurm_dir / "array.sh").string();
  scripts.collect_script = (slurm_dir / "collect.sh").string();
  scripts.tasks = tasks.size();
  write_file_atomically(scripts.array_script, array.str());
  write_file_atomically(scripts.collect_script, collect.str());
  for (const auto& f : {scripts.array_script, scripts.collect_script})
    fs::permissions(f, fs::perms::owner_exec | fs::perms::group_exec | fs::perms::others_exec,
                    fs::perm_options::add);
  // A run of an earlier submission must not pass for one of this one.
  forget_previous_results(tasks);
  return scripts;
}

std::pair<std::string, std::string> submit_batch_scripts(const BatchScripts& scripts) {
  const std::string array = submit(shell_quoted(scripts.array_script), "array job");
  const std::string collect =
      submit("--dependency=afterany:" + array + " " + shell_quoted(scripts.collect_script), "collect job");
  return {array, collect};
}

}  // namespace wisp
