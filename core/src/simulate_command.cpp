#include "simulate_command.hpp"

#include "commands.hpp"

#include <chrono>
#include <filesystem>
#include <iomanip>
#include <map>
#include <ostream>

#include "commands.hpp"
#include "loader.hpp"
#include "runtime.hpp"
#include "wisp/error.hpp"
#include "wisp/source.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;

constexpr const char* kUsage =
    "usage: wisp simulate CONFIG --output DIR [--set key=value]... [--source N]\n"
    "                     [--plugin-path DIR]...\n"
    "  runs the simulator source of CONFIG (the first `type: sim`, or sources[N]) and writes\n"
    "  what it yields to DIR: rgb/, depth/, rgb.txt, depth.txt, groundtruth.txt, wifi.csv,\n"
    "  odometry.csv, range.csv, aps.csv, world.yaml, world.svg, contact_sheet.png\n"
    "\n"
    "  CONFIG            a run config with a `type: sim` source\n"
    "  --output DIR, -o  where to write the sequence\n"
    "  --set key=value   override one key of CONFIG (repeatable)\n"
    "  --source N        the source to simulate, by index (default: the first sim)\n"
    "  --plugin-path DIR look for plugins in DIR first (repeatable)\n"
    "  -h, --help        this text\n";

bool take_value(const std::vector<std::string>& args, size_t& i, const std::string& flag,
                std::string& value) {
  return take_flag_value(args, i, flag, value, "simulate");
}

ConfigNode scalar(const std::string& text) {
  ConfigNode n;
  n.kind = ConfigNode::Kind::kScalar;
  n.scalar = text;
  n.location.file = "--output";
  return n;
}

}  // namespace

int simulate_command(const std::vector<std::string>& args, std::ostream& out, std::ostream& err) {
  std::string config_path, output, source_index;
  std::vector<std::string> overrides;
  for (size_t i = 0; i < args.size(); ++i) {
    std::string v;
    if (take_value(args, i, "--set", v)) {
      overrides.push_back(v);
    } else if (take_plugin_path(args, i, "simulate")) {
    } else if (take_value(args, i, "--output", v) || take_value(args, i, "-o", v)) {
      if (v.empty()) throw ConfigError("wisp simulate: --output: expected a folder, found ''");
      output = v;
    } else if (take_value(args, i, "--source", v)) {
      source_index = v;
    } else if (args[i] == "-h" || args[i] == "--help") {
      out << kUsage;
      return kExitOk;
    } else if (!args[i].empty() && args[i][0] == '-') {
      throw ConfigError("wisp simulate: unknown option '" + args[i] + "'\n" + kUsage);
    } else if (config_path.empty()) {
      config_path = args[i];
    } else {
      throw ConfigError("wisp simulate: one CONFIG expected, found a second: '" + args[i] + "'");
    }
  }
  if (config_path.empty() || output.empty())
    throw ConfigError(std::string("wisp simulate: expected CONFIG and --output DIR\n") + kUsage);

  std::shared_ptr<ConfigNode> root = load_run_config(config_path, overrides);
  ConfigNode* sources = root->find("sources");
  size_t index = sources ? sources->items.size() : 0;
  if (!source_index.empty()) {
    try {
      index = static_cast<size_t>(std::stoul(source_index));
    } catch (const std::exception&) {
      throw ConfigError("wisp simulate: --source: expected an index, found '" + source_index + "'");
    }
  } else if (sources) {
    for (size_t i = 0; i < sources->items.size() && index == sources->items.size(); ++i) {
      const ConfigNode* type = sources->items[i].find("type");
      if (type && type->scalar == "sim") index = i;
    }
  }
  if (!sources || index >= sources->items.size())
    throw ConfigError(config_path + ": sources: no simulator source (`type: sim`) to run");
  ConfigNode& section = sources->items[index];
  const ConfigNode* type_node = section.find("type");
  if (!type_node || !type_node->is_scalar())
    throw ConfigError(config_path + ": sources[" + std::to_string(index) + "]: no `type:`");
  const std::string type = type_node->scalar;  // a copy: set() below may move the entries
  // The simulator writes the files itself: point its export at the output folder.
  ConfigNode* exp = section.find("export");
  if (!exp) exp = &section.set("export", ConfigNode{});
  exp->set("dir", scalar(fs::absolute(output).lexically_normal().string()));

  PluginLoader loader(plugin_paths(*root));
  const FoundPlugin& plugin = loader.find(type, PluginKind::kSource);
  const std::string path = "sources[" + std::to_string(index) + "]";
  plugin.descriptor->schema().validate(section, path + " (" + type + ")",
                                       {"type", "name", "inputs"});
  const ConfigNode* name = section.find("name");
  const std::string instance =
      name && name->is_scalar() && !name->scalar.empty() ? name->scalar : type;
  const Config run(root, root.get(), "", 0);
  const uint64_t seed = derive_seed(static_cast<uint64_t>(read_run_settings(run).seed), instance);

  const auto start = std::chrono::steady_clock::now();
  PluginHandle<Source> source = loader.create<Source>(plugin, Config(root, &section, path, seed));
  std::map<std::string, size_t> counts;
  source->start();
  try {
    while (auto s = source->next()) ++counts[s->stream];
  } catch (...) {
    source->stop();
    throw;
  }
  source->stop();
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  out << "simulated '" << instance << "':";
  for (const auto& [stream, n] : counts) out << " " << n << " " << stream;
  out << std::fixed << std::setprecision(2) << " in " << seconds << " s\noutputs: " << output
      << "/\n";
  (void)err;
  return kExitOk;
}

}  // namespace wisp
