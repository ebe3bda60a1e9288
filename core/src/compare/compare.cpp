#include "compare/compare.hpp"

#include <atomic>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>
#include <mutex>
#include <sstream>
#include <thread>

#include "commands.hpp"
#include "compare/compare_results.hpp"
#include "compare/slurm_executor.hpp"
#include "outputs/write_outputs.hpp"
#include "runtime.hpp"
#include "wisp/error.hpp"
#include "wisp/option_binding.hpp"

namespace wisp {
namespace fs = std::filesystem;

namespace {

// A compare file's keys; `variants` is read item by item in load_compare_spec().
struct CompareKeys {
  std::optional<std::string> description;
  std::string base;
  std::vector<int64_t> seeds = {1};
  std::optional<std::string> output;
  int jobs = 0;
  std::vector<std::string> set;
};

const OptionBinding<CompareKeys>& compare_binding() {
  using O = CompareKeys;
  static const auto b = OptionBinding<O>()
      .optional_text("description", "What this comparison is for.",
                     [](O& o) -> std::optional<std::string>& { return o.description; })
      .path("base", "The run config every variant starts from.",
            [](O& o) -> std::string& { return o.base; })
      .required()
      .integers("seeds", "", "run.seed values; every variant runs once per seed, on identical input.",
                [](O& o) -> std::vector<int64_t>& { return o.seeds; })
      .read_by_plugin("variants", ValueType::kList, "",
                      "A list of {name, set: [\"key=value\", ...]}: the overrides that make each "
                      "variant. The first is the reference of the ratios.")
      .required()
      .optional_text("output",
                     "Output folder (relative to the current directory); default out/<file name>.",
                     [](O& o) -> std::optional<std::string>& { return o.output; })
      .integer("jobs", "", 0, 1024, "Runs in parallel; 0: one per core.",
               [](O& o) -> int& { return o.jobs; })
      .strings("set",
               "Overrides applied to every variant before its own (e.g. a shorter run for a quick "
               "look: `--set 'set=[sources.0.robot.max_duration_s=60]'`).",
               [](O& o) -> std::vector<std::string>& { return o.set; });
  return b;
}

}  // namespace

Schema compare_schema() { return compare_binding().schema(); }

CompareSpec load_compare_spec(const std::string& path, const std::vector<std::string>& overrides) {
  auto root = std::make_shared<ConfigNode>(load_config_file(path));
  for (const auto& o : overrides) apply_override(*root, o);
  compare_schema().validate(*root, "");
  const Config c(root, root.get(), "", 0);
  const CompareKeys keys = compare_binding().read(c);
  CompareSpec spec;
  spec.file = path;
  spec.base_config = keys.base;
  spec.seeds = keys.seeds;
  if (spec.seeds.empty()) c.fail("seeds", "expected at least one seed");
  spec.jobs = keys.jobs;
  spec.working_directory = fs::current_path().string();
  spec.output_dir = keys.output ? *keys.output : "out/" + fs::path(path).stem().string();
  for (const Config& v : c.items("variants")) {
    const ConfigNode* node = v.node();
    if (!node || !node->is_map())
      throw ConfigError(v.where().str() + ": " + v.path() +
                        ": expected a map {name: ..., set: [\"key=value\", ...]}");
    for (const auto& [key, value] : node->entries)
      if (key != "name" && key != "set")
        throw ConfigError(value.location.str() + ": " + v.path() + "." + key +
                          ": unknown key; a variant has `name` and `set`");
    CompareVariant variant;
    variant.name = v.get_string("name");
    variant.overrides = keys.set;
    if (v.has("set"))
      for (const auto& o : v.get_strings("set")) variant.overrides.push_back(o);
    // The name becomes a folder of the output: one path component, no reserved name.
    const bool plain = !variant.name.empty() && variant.name != "." && variant.name != ".." &&
                       variant.name.find_first_not_of(
                           "abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789._-") ==
                           std::string::npos;
    if (!plain)
      v.fail("name", "expected a folder name of letters, digits, '.', '_' and '-', found '" +
                         variant.name + "'");
    if (variant.name == "logs" || variant.name == "slurm")
      v.fail("name", "'" + variant.name + "' is the compare's own folder; choose another name");
    for (const auto& existing : spec.variants)
      if (existing.name == variant.name) v.fail("name", "variant '" + variant.name + "' twice");
    spec.variants.push_back(std::move(variant));
  }
  if (spec.variants.empty()) c.fail("variants", "expected at least one variant");
  return spec;
}

std::vector<CompareTask> compare_tasks(const CompareSpec& spec) {
  std::vector<CompareTask> tasks;
  for (size_t v = 0; v < spec.variants.size(); ++v)
    for (int64_t seed : spec.seeds) {
      CompareTask t;
      t.index = tasks.size();
      t.variant = v;
      t.seed = seed;
      t.run.config_path = spec.base_config;
      t.run.overrides = spec.variants[v].overrides;
      t.run.overrides.push_back("run.seed=" + std::to_string(seed));
      t.run.output_dir = (fs::path(spec.output_dir) / spec.variants[v].name /
                          ("seed_" + std::to_string(seed)))
                             .string();
      t.run.quiet = true;
      t.run.replace_output = true;  // the compare owns its runs' folders
      t.run.command_line =
          "wisp compare " + spec.file + " (variant " + spec.variants[v].name + ")";
      tasks.push_back(std::move(t));
    }
  return tasks;
}

namespace {

std::unique_ptr<Run> load_task(const CompareTask& task, const CompareSpec& spec) {
  try {
    return std::make_unique<Run>(task.run);
  } catch (const Error& e) {
    throw ConfigError("variant '" + spec.variants[task.variant].name + "' (seed " +
                      std::to_string(task.seed) + "): " + e.what());
  }
}

}  // namespace

void forget_previous_results(const std::vector<CompareTask>& tasks) {
  for (const CompareTask& t : tasks) {
    std::error_code ignored;
    fs::remove(fs::path(t.run.output_dir) / "metrics.json", ignored);
  }
}

void validate_compare_tasks(const std::vector<CompareTask>& tasks, const CompareSpec& spec) {
  for (const CompareTask& t : tasks) load_task(t, spec);
}

void run_compare_locally(const CompareSpec& spec, std::ostream& log, bool quiet) {
  const std::vector<CompareTask> tasks = compare_tasks(spec);
  // Every config is validated and every plugin loaded before the first run starts.
  std::vector<std::unique_ptr<Run>> runs;
  for (const CompareTask& t : tasks) runs.push_back(load_task(t, spec));
  forget_previous_results(tasks);
  std::vector<std::string> errors(tasks.size());
  std::vector<int> codes(tasks.size(), 0);
  std::atomic<size_t> next{0};
  std::mutex log_mutex;
  size_t done = 0;
  auto worker = [&] {
    for (size_t i = next++; i < tasks.size(); i = next++) {
      const CompareTask& t = tasks[i];
      try {
        std::ostringstream run_log;
        write_outputs(runs[i]->execute(run_log), t.run.output_dir);
      } catch (const Error& e) {
        errors[i] = e.what();
        codes[i] = e.exit_code();
      } catch (const std::exception& e) {
        errors[i] = e.what();
        codes[i] = kExitFailure;
      }
      runs[i].reset();  // free the plugins and their state as soon as possible
      std::lock_guard<std::mutex> lock(log_mutex);
      ++done;
      if (!quiet)
        log << "compare: " << done << "/" << tasks.size() << " " << spec.variants[t.variant].name
            << " seed " << t.seed << (errors[i].empty() ? "" : " FAILED") << "\n";
    }
  };
  const unsigned cores = std::max(1u, std::thread::hardware_concurrency());
  const size_t jobs = std::min<size_t>(tasks.size(), spec.jobs > 0 ? spec.jobs : cores);
  std::vector<std::thread> pool;
  for (size_t j = 1; j < jobs; ++j) pool.emplace_back(worker);
  worker();
  for (auto& th : pool) th.join();
  for (size_t i = 0; i < tasks.size(); ++i)
    if (!errors[i].empty())
      throw Error("variant '" + spec.variants[tasks[i].variant].name + "' seed " +
                      std::to_string(tasks[i].seed) + ": " + errors[i],
                  codes[i]);
}

namespace {

constexpr const char* kCompareUsage =
    "usage: wisp compare CONFIG [--set key=value]... [--output DIR] [--jobs N] [--quiet]\n"
    "                    [--executor local|slurm|print] [--partition P] [--time T]\n"
    "                    [--cpus-per-task N] [--sbatch-arg ARG]... [--plugin-path DIR]...\n"
    "       wisp compare --collect DIR\n";

int parse_count(const std::string& flag, const std::string& v) {
  size_t used = 0;
  int n = -1;
  try {
    n = std::stoi(v, &used);
  } catch (const std::exception&) {
  }
  if (n < 0 || used != v.size())
    throw ConfigError("wisp compare: " + flag + " expects a whole number >= 0, found '" + v + "'");
  return n;
}

std::string this_executable() {
  std::error_code error;
  const fs::path self = fs::read_symlink("/proc/self/exe", error);
  if (error)
    throw Error("wisp compare: cannot find this program's own path (/proc/self/exe: " +
                    error.message() + ") for the batch scripts",
                kExitFailure);
  return self.string();
}

// Writes the report and prints it; kExitIncomplete when runs are missing.
int collect(const CompareSpec& spec, std::ostream& out, std::ostream& err) {
  const bool complete = write_compare_report(spec);
  std::ifstream md(fs::path(spec.output_dir) / "compare.md");
  out << md.rdbuf();
  out << "outputs: " << spec.output_dir << "/\n";
  if (complete) return kExitOk;
  err << "wisp compare: the report is incomplete (runs missing, named in compare.md)\n";
  return kExitIncomplete;
}

}  // namespace

int compare_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::string path, output, executor = "local", collect_dir;
  std::vector<std::string> overrides;
  SlurmOptions slurm;
  bool quiet = false;
  bool slurm_flags = false;
  int jobs = -1;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    std::string v;
    if (take_flag_value(args, i, "--set", v, "compare")) {
      overrides.push_back(v);
    } else if (take_plugin_path(args, i, "compare")) {
    } else if (take_flag_value(args, i, "--output", v, "compare") ||
               take_flag_value(args, i, "-o", v, "compare")) {
      if (v.empty()) throw ConfigError("wisp compare: --output: expected a folder, found ''");
      output = v;
    } else if (take_flag_value(args, i, "--jobs", v, "compare") ||
               take_flag_value(args, i, "-j", v, "compare")) {
      jobs = parse_count("--jobs", v);
    } else if (take_flag_value(args, i, "--executor", v, "compare")) {
      if (v != "local" && v != "slurm" && v != "print")
        throw ConfigError("wisp compare: --executor: expected local, slurm or print, found '" +
                          v + "'");
      executor = v;
    } else if (take_flag_value(args, i, "--partition", v, "compare")) {
      slurm.partition = v;
      slurm_flags = true;
    } else if (take_flag_value(args, i, "--time", v, "compare")) {
      slurm.time = v;
      slurm_flags = true;
    } else if (take_flag_value(args, i, "--cpus-per-task", v, "compare")) {
      slurm.cpus_per_task = parse_count("--cpus-per-task", v);
      slurm_flags = true;
    } else if (take_flag_value(args, i, "--sbatch-arg", v, "compare")) {
      if (v.empty() || v[0] != '-' || v.find('\n') != std::string::npos)
        throw ConfigError("wisp compare: --sbatch-arg: expected one sbatch option such as "
                          "--mem=8G, found '" + v + "'");
      slurm.sbatch_args.push_back(v);
      slurm_flags = true;
    } else if (take_flag_value(args, i, "--collect", v, "compare")) {
      collect_dir = v;
    } else if (a == "--quiet" || a == "-q") {
      quiet = true;
    } else if (a == "-h" || a == "--help") {
      out << kCompareUsage
          << "\n"
             "Runs every variant x seed of a compare file (`wisp config explain compare`), each\n"
             "the same `wisp run` of its base config with the variant's overrides, on identical\n"
             "input, and writes compare.md, compare.json and the overlaid plots. The report is\n"
             "read back from the runs' folders, whichever executor ran them.\n"
             "\n"
             "  CONFIG            the compare YAML (base, seeds, variants: {name, set: [...]})\n"
             "  --set key=value   override a key of the compare file itself (e.g. 'seeds=[1]')\n"
             "  --output DIR, -o  the output folder (default out/<file name>), one sub-folder a\n"
             "                    variant and seed\n"
             "  --jobs N, -j      local executor: runs in parallel, threads of this process\n"
             "                    (default one a core)\n"
             "  --executor E      local (default): run here; slurm: submit one job array (a task\n"
             "                    a variant and seed) and a collect job that depends on it;\n"
             "                    print: write those scripts to DIR/slurm/ without submitting.\n"
             "                    With slurm, DIR must be on a filesystem every node shares:\n"
             "                    the tasks write their runs there, the collect job reads them\n"
             "  --partition P     slurm: the partition of both jobs (default: the cluster's)\n"
             "  --time T          slurm: time limit of each task (e.g. 1:00:00)\n"
             "  --cpus-per-task N slurm: CPUs of each task\n"
             "  --sbatch-arg ARG  slurm: one more sbatch option for both jobs (e.g. --mem=8G,\n"
             "                    --account=lab); repeatable\n"
             "  --collect DIR     only write the report from the runs in DIR (a compare's output\n"
             "                    folder); runs that did not finish are named with their logs\n"
             "                    and the report is marked incomplete (exit 5)\n"
             "  --plugin-path DIR look for plugins in DIR first (repeatable; the runs and the\n"
             "                    batch scripts get it too)\n"
             "  --quiet, -q       no progress lines\n"
             "  -h, --help        this text\n";
      return kExitOk;
    } else if (!a.empty() && a[0] == '-') {
      throw ConfigError("wisp compare: unknown option '" + a + "' (wisp compare --help)");
    } else if (path.empty()) {
      path = a;
    } else {
      throw ConfigError("wisp compare: one CONFIG expected, found a second: '" + a + "'");
    }
  }
  if (!collect_dir.empty()) {
    if (!path.empty() || !overrides.empty() || !output.empty())
      throw ConfigError("wisp compare: --collect DIR takes no CONFIG, --set or --output (the "
                        "folder holds the compare's spec)");
    return collect(read_compare_spec(collect_dir), out, err);
  }
  if (path.empty()) throw ConfigError(std::string("wisp compare: expected a compare CONFIG file\n") +
                                      kCompareUsage);
  if (slurm_flags && executor == "local")
    throw ConfigError("wisp compare: --partition, --time, --cpus-per-task and --sbatch-arg are "
                      "for --executor slurm or print");
  CompareSpec spec = load_compare_spec(path, overrides);
  if (!output.empty()) spec.output_dir = output;
  if (jobs >= 0) spec.jobs = jobs;
  if (executor != "local") {
    validate_compare_tasks(compare_tasks(spec), spec);
    const BatchScripts scripts = write_batch_scripts(spec, slurm, this_executable());
    if (executor == "print") {
      out << "wrote " << scripts.array_script << " (" << scripts.tasks << " array tasks) and "
          << scripts.collect_script << "\nsubmit with:\n  jobid=$(sbatch --parsable "
          << scripts.array_script << ")\n  sbatch --dependency=afterany:$jobid "
          << scripts.collect_script << "\n";
      return kExitOk;
    }
    const auto [array, collect_job] = submit_batch_scripts(scripts);
    out << "submitted job array " << array << " (" << scripts.tasks << " tasks) and collect job "
        << collect_job << " (after the array)\nlogs: " << fs::absolute(spec.output_dir).string()
        << "/logs/, report: " << fs::absolute(spec.output_dir).string() << "/compare.md\n";
    return kExitOk;
  }
  write_compare_spec(spec);
  try {
    run_compare_locally(spec, err, quiet);
  } catch (const Error&) {
    write_compare_report(spec);  // what did finish, marked incomplete
    throw;
  }
  return collect(spec, out, err);
}

}  // namespace wisp
