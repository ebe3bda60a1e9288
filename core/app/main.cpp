// The `wisp` command: a thin dispatcher over libwisp_core. Every error ends here as a message
// and a distinct exit code (see wisp/error.hpp), never as an uncaught exception.
#include <exception>
#include <filesystem>
#include <csignal>
#include <iostream>
#include <string>
#include <vector>

#include "app_extensions.hpp"
#include "commands.hpp"
#include "compare/compare.hpp"
#include "codec_command.hpp"
#include "eval_command.hpp"
#include "results_command.hpp"
#include "simulate_command.hpp"
#include "wisp/error.hpp"
#include "wisp/version.hpp"

namespace {

const char* kUsage =
    "usage: wisp <command> [options]\n"
    "\n"
    "commands:\n"
    "  run CONFIG [--set key=value]... [--output DIR] [--force] [--plugin-path DIR] [--quiet]\n"
    "                         run the experiment a YAML file describes\n"
    "  eval --ref REF --est EST [--format tum|kitti|euroc|bag] [-a] [-s] [--t_max_diff S]\n"
    "       [-r RELATION] [--rpe] [--delta D --delta_unit f|m|d|r|s] [--json] ...\n"
    "                         ATE and RPE of a trajectory against a reference, as evo\n"
    "                         (see 'wisp eval --help')\n"
    "  results FILE... [--json]\n"
    "                         eval results and runs' metrics.json side by side (as evo_res)\n"
    "  compare CONFIG [--set key=value]... [--output DIR] [--jobs N] [--quiet]\n"
    "          [--executor local|slurm|print] [--partition P] [--time T] [--sbatch-arg A]\n"
    "                         run variants x seeds of an experiment on identical input and\n"
    "                         tabulate them (e.g. graph vs ekf), here or as a Slurm array\n"
    "  compare --collect DIR  write a compare's report from the runs in DIR\n"
    "  simulate CONFIG --output DIR [--set key=value]... [--source N]\n"
    "                         write the simulator's data to disk (TUM-style RGB-D, wifi.csv,\n"
    "                         odometry.csv, aps.csv, world.yaml, world.svg, contact sheet)\n"
    "  codec encode|decode --codec NAME [--set k=v]... IN OUT | codec bench DIR [--json]\n"
    "                         encode/decode images with a codec plugin; ratio and speed of\n"
    "                         every codec on a folder of depth PNGs\n"
    "  plugins [--json] [--plugin-path DIR]...\n"
    "                         list the plugins found and where\n"
    "  config explain PLUGIN [--markdown] [--plugin-path DIR]\n"
    "                         every key of a plugin (or `run` for the run file) with type,\n"
    "                         unit, default and doc\n"
    "  config show CONFIG [--set key=value]...\n"
    "                         the effective configuration after includes and overrides\n"
    "  --version              print the version\n"
    "%EXTRA%"
    "\n"
    "\n"
    "every command takes --help (wisp COMMAND --help) and lists its options.\n"
    "exit codes: 0 ok, 1 other failure, 2 usage or config error, 3 input-data error,\n"
    "            4 plugin-load error, 5 compare report written without some runs\n";

std::string usage(const wisp::AppExtensions& ext) {
  std::string text = kUsage, extra;
  for (const auto& c : ext.commands) extra += c.usage;
  text.replace(text.find("%EXTRA%"), 7, extra);
  return text;
}

}  // namespace

int main(int argc, char** argv) {
  // A file-size limit (ulimit -f) or a full disk must fail the write with an error the output
  // writers report, not kill the process with SIGXFSZ half-way through a file.
  std::signal(SIGXFSZ, SIG_IGN);
  std::vector<std::string> args(argv + 1, argv + argc);
  const wisp::AppExtensions ext = wisp::app_extensions();
  const std::string help = usage(ext);
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  try {
    if (args.empty() || args[0] == "-h" || args[0] == "--help" || args[0] == "help") {
      (args.empty() ? std::cerr : std::cout) << help;
      return args.empty() ? wisp::kExitUsage : wisp::kExitOk;
    }
    if (args[0] == "--version" || args[0] == "version") {
      std::cout << "wisp " << WISP_VERSION_STRING << " (plugin API " << WISP_API_VERSION << ")\n";
      return wisp::kExitOk;
    }
    const std::string command = args[0];
    const std::vector<std::string> rest(args.begin() + 1, args.end());
    if (command == "run") return wisp::run_command(rest, command_line, std::cout, std::cerr);
    if (command == "eval")
      return wisp::run_eval_command(rest, std::cout, std::cerr, ext.eval_formats);
    if (command == "compare") return wisp::compare_command(rest, std::cout, std::cerr);
    if (command == "results") return wisp::run_results_command(rest, std::cout, std::cerr);
    if (command == "simulate") return wisp::simulate_command(rest, std::cout, std::cerr);
    if (command == "codec") {
      std::error_code error;  // no path: bench then measures this process's malloc only
      const std::string self = std::filesystem::read_symlink("/proc/self/exe", error).string();
      return wisp::codec_command(rest, std::cout, std::cerr, error ? "" : self);
    }
    if (command == "plugins") return wisp::plugins_command(rest, std::cout, std::cerr);
    if (command == "config") return wisp::config_command(rest, std::cout, std::cerr);
    for (const auto& c : ext.commands)
      if (c.name == command) return c.run(rest, std::cout, std::cerr);
    std::vector<std::string> commands = {"run",     "eval",   "compare", "results", "simulate",
                                         "codec",   "plugins", "config", "version", "help"};
    for (const auto& c : ext.commands) commands.push_back(c.name);
    const std::string best = wisp::closest(command, commands);
    std::cerr << "wisp: unknown command '" << command << "'"
              << (best.empty() ? "" : "; did you mean '" + best + "'?") << "\n\n"
              << help;
    return wisp::kExitUsage;
  } catch (const wisp::Error& e) {
    std::cerr << "wisp: error: " << e.what() << "\n";
    return e.exit_code();
  } catch (const std::exception& e) {
    std::cerr << "wisp: internal error: " << e.what() << "\n";
    return wisp::kExitFailure;
  } catch (...) {
    std::cerr << "wisp: internal error: unknown exception\n";
    return wisp::kExitFailure;
  }
}
