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
#include "runtime.hpp"
#include "wisp/error.hpp"

namespace wisp {
namespace fs = std::filesystem;

Schema compare_schema() {
  Schema s;
  s.optional("description", ValueType::kString, "", "What this comparison is for.");
  s.require("base", ValueType::kPath, "", "The run config every variant starts from.");
  s.add("seeds", ValueType::kIntList, "[1]", "",
        "run.seed values; every variant runs once per seed, on identical input.");
  s.require("variants", ValueType::kList, "",
            "A list of {name, set: [\"key=value\", ...]}: the overrides that make each variant. "
            "The first is the reference of the ratios.");
  s.optional("output", ValueType::kString, "",
             "Output folder (relative to the current directory); default out/<file name>.");
  s.add("jobs", ValueType::kInt, "0", "", "Runs in parallel; 0: one per core.").range(0, 1024);
  s.add("set", ValueType::kStringList, "[]", "",
        "Overrides applied to every variant before its own (e.g. a shorter run for a quick "
        "look: `--set 'set=[sources.0.robot.max_duration_s=60]'`).");
  return s;
}

CompareSpec load_compare_spec(const std::string& path, const std::vector<std::string>& overrides) {
  auto root = std::make_shared<ConfigNode>(load_config_file(path));
  for (const auto& o : overrides) apply_override(*root, o);
  compare_schema().validate(*root, "");
  const Config c(root, root.get(), "", 0);
  CompareSpec spec;
  spec.file = path;
  spec.base_config = c.get_path("base");
  spec.seeds = c.get_ints("seeds");
  if (spec.seeds.empty()) c.fail("seeds", "expected at least one seed");
  spec.jobs = static_cast<int>(c.get_int("jobs"));
  spec.output_dir = c.has("output") ? c.get_string("output")
                                    : "out/" + fs::path(path).stem().string();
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
    variant.overrides = c.get_strings("set");
    if (v.has("set"))
      for (const auto& o : v.get_strings("set")) variant.overrides.push_back(o);
    for (const auto& existing : spec.variants)
      if (existing.name == variant.name) v.fail("name", "variant '" + variant.name + "' twice");
    spec.variants.push_back(std::move(variant));
  }
  if (spec.variants.empty()) c.fail("variants", "expected at least one variant");
  return spec;
}

std::vector<CompareRun> run_compare(const CompareSpec& spec, std::ostream& log, bool quiet) {
  struct Task {
    size_t variant;
    int64_t seed;
    std::unique_ptr<Run> run;
    std::string output;
  };
  std::vector<Task> tasks;
  // Every config is validated and every plugin loaded before the first run starts.
  for (size_t v = 0; v < spec.variants.size(); ++v)
    for (int64_t seed : spec.seeds) {
      RunOptions o;
      o.config_path = spec.base_config;
      o.overrides = spec.variants[v].overrides;
      o.overrides.push_back("run.seed=" + std::to_string(seed));
      o.output_dir = (fs::path(spec.output_dir) / spec.variants[v].name /
                      ("seed_" + std::to_string(seed)))
                         .string();
      o.quiet = true;
      o.command_line = "wisp compare " + spec.file + " (variant " + spec.variants[v].name + ")";
      try {
        tasks.push_back({v, seed, std::make_unique<Run>(o), o.output_dir});
      } catch (const Error& e) {
        throw ConfigError("variant '" + spec.variants[v].name + "' (seed " +
                          std::to_string(seed) + "): " + e.what());
      }
    }
  std::vector<CompareRun> runs(tasks.size());
  std::vector<std::string> errors(tasks.size());
  std::vector<int> codes(tasks.size(), 0);
  std::atomic<size_t> next{0};
  std::mutex log_mutex;
  size_t done = 0;
  auto worker = [&] {
    for (size_t i = next++; i < tasks.size(); i = next++) {
      Task& t = tasks[i];
      try {
        std::ostringstream run_log;
        runs[i].variant = t.variant;
        runs[i].seed = t.seed;
        runs[i].record = t.run->execute(run_log);
        runs[i].summary = write_outputs(runs[i].record, t.output);
      } catch (const Error& e) {
        errors[i] = e.what();
        codes[i] = e.exit_code();
      } catch (const std::exception& e) {
        errors[i] = e.what();
        codes[i] = kExitFailure;
      }
      t.run.reset();  // free the plugins and their state as soon as possible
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
  return runs;
}

int compare_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::string path, output;
  std::vector<std::string> overrides;
  bool quiet = false;
  int jobs = -1;
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    std::string v;
    if (take_flag_value(args, i, "--set", v, "compare")) {
      overrides.push_back(v);
    } else if (take_flag_value(args, i, "--output", v, "compare") ||
               take_flag_value(args, i, "-o", v, "compare")) {
      output = v;
    } else if (take_flag_value(args, i, "--jobs", v, "compare") ||
               take_flag_value(args, i, "-j", v, "compare")) {
      try {
        jobs = std::stoi(v);
      } catch (const std::exception&) {
        throw ConfigError("wisp compare: --jobs expects a number, found '" + v + "'");
      }
    } else if (a == "--quiet" || a == "-q") {
      quiet = true;
    } else if (a == "-h" || a == "--help") {
      out << "usage: wisp compare CONFIG [--set key=value]... [--output DIR] [--jobs N] [--quiet]\n"
             "\n"
             "Runs every variant x seed of a compare file (`wisp config explain compare`), each\n"
             "the same `wisp run` of its base config with the variant's overrides, on identical\n"
             "input, and writes compare.md, compare.json and the overlaid plots.\n"
             "\n"
             "  CONFIG            the compare YAML (base, seeds, variants: {name, set: [...]})\n"
             "  --set key=value   override a key of the compare file itself (e.g. 'seeds=[1]')\n"
             "  --output DIR, -o  the output folder (default out/<file name>), one sub-folder a\n"
             "                    variant and seed\n"
             "  --jobs N, -j      runs in parallel, threads of this process (default one a core)\n"
             "  --quiet, -q       no progress lines\n"
             "  -h, --help        this text\n";
      return kExitOk;
    } else if (!a.empty() && a[0] == '-') {
      throw ConfigError("wisp compare: unknown option '" + a + "'");
    } else if (path.empty()) {
      path = a;
    } else {
      throw ConfigError("wisp compare: one CONFIG expected, found a second: '" + a + "'");
    }
  }
  if (path.empty()) throw ConfigError("wisp compare: expected a compare CONFIG file");
  CompareSpec spec = load_compare_spec(path, overrides);
  if (!output.empty()) spec.output_dir = output;
  if (jobs >= 0) spec.jobs = jobs;
  const auto runs = run_compare(spec, err, quiet);
  write_compare_report(spec, runs);
  std::ifstream md(fs::path(spec.output_dir) / "compare.md");
  out << md.rdbuf();
  out << "outputs: " << spec.output_dir << "/\n";
  return kExitOk;
}

}  // namespace wisp
