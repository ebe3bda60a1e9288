#include "commands.hpp"
#include "outputs/json_text.hpp"

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <sstream>
#include <iostream>
#include <ostream>

#include <nlohmann/json.hpp>

#include "compare/compare.hpp"
#include "eval_command.hpp"
#include "loader.hpp"
#include "outputs/write_outputs.hpp"
#include "runtime.hpp"
#include "wisp/error.hpp"

namespace wisp {
bool take_flag_value(const std::vector<std::string>& args, size_t& i, const std::string& flag,
                     std::string& value, const std::string& command) {
  const std::string& a = args[i];
  if (a == flag) {
    if (i + 1 >= args.size())
      throw ConfigError("wisp " + command + ": " + flag + ": expected a value after it");
    value = args[++i];
  } else if (a.rfind(flag + "=", 0) == 0) {
    value = a.substr(flag.size() + 1);
  } else {
    return false;
  }
  // An empty folder would silently fall back to the default one.
  if (value.empty() && (flag == "--output" || flag == "-o"))
    throw ConfigError("wisp " + command + ": " + flag + ": expected a folder, found an empty value");
  return true;
}

bool take_plugin_path(const std::vector<std::string>& args, size_t& i, const std::string& command) {
  std::string dir;
  if (!take_flag_value(args, i, "--plugin-path", dir, command)) return false;
  std::error_code error;
  if (!std::filesystem::is_directory(dir, error))
    throw ConfigError("wisp " + command + ": --plugin-path " + dir + ": not a folder");
  const char* old = std::getenv("WISP_PLUGIN_PATH");
  const std::string value =
      std::filesystem::absolute(dir).string() + (old && *old ? std::string(":") + old : "");
  ::setenv("WISP_PLUGIN_PATH", value.c_str(), 1);
  return true;
}

int run_command(const std::vector<std::string>& args, const std::string& command_line,
                std::ostream& out, std::ostream& err) {
  RunOptions options;
  options.command_line = command_line;
  for (size_t i = 0; i < args.size(); ++i) {
    std::string v;
    if (take_flag_value(args, i, "--set", v, "run")) {
      options.overrides.push_back(v);
    } else if (take_plugin_path(args, i, "run")) {
    } else if (take_flag_value(args, i, "--output", v, "run") ||
               take_flag_value(args, i, "-o", v, "run")) {
      options.output_dir = v;
    } else if (args[i] == "--quiet" || args[i] == "-q") {
      options.quiet = true;
    } else if (args[i] == "--force" || args[i] == "-f") {
      options.replace_output = true;
    } else if (args[i] == "-h" || args[i] == "--help") {
      out << "usage: wisp run CONFIG [--set key=value]... [--output DIR] [--force]\n"
             "                [--plugin-path DIR]... [--quiet]\n"
             "\n"
             "Runs the experiment CONFIG describes: its sources, merged by time, through its\n"
             "sensors into its estimator; writes the trajectory, maps, metrics, report and plots.\n"
             "\n"
             "  CONFIG            the run's YAML file (`wisp config explain run`: its keys;\n"
             "                    `wisp config explain PLUGIN`: a plugin's)\n"
             "  --set key=value   override one key before validation: a dotted path and a YAML\n"
             "                    value, e.g. sources.0.path=DIR or 'estimator={type: ekf}';\n"
             "                    repeatable, applied in order; its paths resolve against the\n"
             "                    working folder (the config's own against the config's)\n"
             "  --output DIR, -o  the output folder (default out/<run.name>), written whole:\n"
             "                    it appears once the run is done. A DIR holding a previous run\n"
             "                    is refused; a default one that does becomes out/<name>-2, -3..\n"
             "  --force, -f       replace a previous run in the output folder (in one swap)\n"
             "  --plugin-path DIR look for plugins in DIR first (repeatable; also\n"
             "                    $WISP_PLUGIN_PATH and the config's plugin_path:)\n"
             "  --quiet, -q       no progress line\n"
             "  -h, --help        this text\n"
             "\n"
             "exit codes: 0 ok, 1 other failure, 2 usage or config error, 3 input-data error,\n"
             "            4 plugin-load error\n";
      return kExitOk;
    } else if (!args[i].empty() && args[i][0] == '-') {
      throw ConfigError("wisp run: unknown option '" + args[i] +
                        "' (expected --set, --output, --force, --plugin-path or --quiet; wisp run "
                        "--help)");
    } else if (options.config_path.empty()) {
      options.config_path = args[i];
    } else {
      throw ConfigError("wisp run: one CONFIG expected, found a second: '" + args[i] + "'");
    }
  }
  if (options.config_path.empty())
    throw ConfigError("wisp run: expected a CONFIG file (usage: wisp run CONFIG [--set k=v]...)");

  Run run(options);
  const RunRecord record = run.execute(err);
  const OutputSummary summary = write_outputs(record, run.output_dir());
  out << "run '" << record.name << "': " << record.samples << " samples, "
      << record.estimate.size() << " poses, " << record.landmarks.size() << " landmarks";
  for (const auto& [instance, map] : record.sensor_landmarks)
    out << " (+" << map.size() << " mapped by " << instance << ")";
  out << ", " << std::fixed << std::setprecision(2) << record.runtime_s << " s\n";
  if (summary.has_ate) {
    out << std::setprecision(4) << "ATE (" << to_string(record.ate_options.alignment)
        << "): rmse " << summary.ate.stats.rmse << " m, median " << summary.ate.stats.median
        << " m, max " << summary.ate.stats.max << " m over " << summary.ate.stats.count
        << " poses\n";
  } else {
    out << "ATE: no ground truth to compare with\n";
  }
  out << "outputs: " << run.output_dir() << "/\n";
  return kExitOk;
}

int eval_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  return run_eval_command(args, out, err);
}

int plugins_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  bool json = false;
  std::vector<std::string> paths;
  for (size_t i = 0; i < args.size(); ++i) {
    std::string v;
    if (args[i] == "-h" || args[i] == "--help") {
      out << "usage: wisp plugins [--json] [--plugin-path DIR]...\n"
             "\n"
             "Lists every plugin found (kind, name, version, summary, library) in the\n"
             "--plugin-path folders, $WISP_PLUGIN_PATH, the build tree and the install prefix, in\n"
             "that order; --json as a list of objects.\n";
      return kExitOk;
    } else if (args[i] == "--json") {
      json = true;
    } else if (take_flag_value(args, i, "--plugin-path", v, "plugins")) {
      paths.push_back(v);
    } else {
      throw ConfigError("wisp plugins: unknown argument '" + args[i] +
                        "' (expected --json or --plugin-path DIR)");
    }
  }
  PluginLoader loader(paths);
  std::vector<std::string> errors;
  const auto found = loader.discover(&errors);
  if (json) {
    nlohmann::json j;
    j["search_paths"] = loader.search_paths();
    j["plugins"] = nlohmann::json::array();
    for (const auto& p : found)
      j["plugins"].push_back({{"name", p.descriptor->name},
                              {"kind", to_string(p.descriptor->kind)},
                              {"version", p.descriptor->version},
                              {"summary", p.descriptor->summary ? p.descriptor->summary : ""},
                              {"file", p.file}});
    j["errors"] = errors;
    // File names are bytes, not always UTF-8 (the descriptor's strings are checked to be):
    // an ill-formed one is written as U+FFFD instead of failing the listing.
    out << json_text(j) << "\n";
  } else {
    out << "search paths:\n";
    for (const auto& p : loader.search_paths()) out << "  " << p << "\n";
    out << "plugins:\n";
    for (const auto& p : found)
      out << "  " << std::left << std::setw(16) << p.descriptor->name << std::setw(10)
          << to_string(p.descriptor->kind) << std::setw(8) << p.descriptor->version << " "
          << (p.descriptor->summary ? p.descriptor->summary : "") << "\n      " << p.file
          << "\n";
    for (const auto& e : errors) err << "wisp plugins: skipped: " << e << "\n";
  }
  return kExitOk;
}

namespace {

// A Markdown table of a schema, for the plugin READMEs (so they cannot drift from the code).
std::string markdown_table(const Schema& schema) {
  std::ostringstream md;
  md << "| key | type | unit | default | range / choices | what it does |\n"
     << "|---|---|---|---|---|---|\n";
  for (const KeySpec& k : schema.keys()) {
    std::string range = "";
    if (k.type == ValueType::kEnum) {
      for (const auto& c : k.choices) range += (range.empty() ? "" : ", ") + c;
    } else if (std::isfinite(k.min) || std::isfinite(k.max)) {
      std::ostringstream r;
      r << "[" << k.min << ", " << k.max << "]";
      range = r.str();
    }
    const std::string def = k.required ? "required" : (k.has_default ? k.default_value : "-");
    md << "| `" << k.key << "` | " << to_string(k.type) << " | " << k.unit << " | `" << def
       << "` | " << range << " | " << k.doc << " |\n";
  }
  return md.str();
}

}  // namespace

int config_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  (void)err;
  const char* usage =
      "usage: wisp config explain PLUGIN [--markdown] [--plugin-path DIR]...\n"
      "       wisp config show CONFIG [--set k=v]... [--plugin-path DIR]...";
  if (args.empty()) throw ConfigError(std::string("wisp config: ") + usage);
  for (const auto& a : args)
    if (a == "-h" || a == "--help") {
      out << usage << "\n\n"
          << "  explain PLUGIN    every key of a plugin (`run` for the run file, `compare` for a\n"
             "                    compare file): type, unit, default, range and doc\n"
             "  --markdown        explain: as the table of the plugin's README\n"
             "  show CONFIG       the effective configuration after includes and --set overrides\n"
             "  --set key=value   show: override one key (repeatable)\n"
             "  --plugin-path DIR look for plugins in DIR first (repeatable)\n"
             "  -h, --help        this text\n";
      return kExitOk;
    }
  if (args[0] == "explain") {
    std::vector<std::string> rest;
    bool markdown = false;
    for (size_t i = 1; i < args.size(); ++i) {
      if (take_plugin_path(args, i, "config explain")) continue;
      if (args[i] == "--markdown") markdown = true;
      else rest.push_back(args[i]);
    }
    if (rest.size() != 1) throw ConfigError(std::string("wisp config explain: ") + usage);
    if (rest[0] == "compare") {
      out << (markdown ? markdown_table(compare_schema())
                       : compare_schema().explain("compare file (wisp compare)"));
      return kExitOk;
    }
    if (rest[0] == "run") {
      out << (markdown ? markdown_table(run_schema())
                       : run_schema().explain("run file (top level)"));
      return kExitOk;
    }
    PluginLoader loader;
    std::vector<std::string> errors;
    for (const auto& p : loader.discover(&errors))
      if (rest[0] == p.descriptor->name) {
        const Schema schema = p.descriptor->schema();
        out << (markdown ? markdown_table(schema)
                         : schema.explain(std::string(p.descriptor->name) + " (" +
                                          to_string(p.descriptor->kind) + " plugin " +
                                          p.descriptor->version + ")"));
        return kExitOk;
      }
    // A library named for the plugin that failed to load says why better than "not found".
    for (const auto& e : errors)
      if (e.find("/" + plugin_file_name(rest[0]) + ":") != std::string::npos)
        throw PluginError("wisp config explain " + rest[0] + ": " + e);
    throw PluginError("wisp config explain: no plugin named '" + rest[0] +
                      "' found (`wisp plugins` lists them; `run` explains the run file)");
  }
  if (args[0] == "show") {
    std::string path;
    std::vector<std::string> overrides;
    for (size_t i = 1; i < args.size(); ++i) {
      std::string v;
      if (take_plugin_path(args, i, "config show")) continue;
      if (take_flag_value(args, i, "--set", v, "config show")) overrides.push_back(v);
      else if (path.empty()) path = args[i];
      else throw ConfigError(std::string("wisp config show: ") + usage);
    }
    if (path.empty()) throw ConfigError(std::string("wisp config show: ") + usage);
    out << to_yaml(*load_run_config(path, overrides));
    return kExitOk;
  }
  throw ConfigError("wisp config: unknown subcommand '" + args[0] + "'; " + usage);
}

}  // namespace wisp
