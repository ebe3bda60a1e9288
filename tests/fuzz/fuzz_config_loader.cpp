// libFuzzer: config loading as `wisp run` does it: a main YAML file including two others,
// then --set overrides and a dump. Input: up to four parts split at NUL bytes (main.yaml,
// a.yaml, b.yaml, then one --set assignment a line), and each top-level scalar read as a
// string and a path (expanding `${...}` references). Only ConfigError may escape.
#include <unistd.h>

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <memory>
#include <string>
#include <vector>

#include "wisp/config.hpp"
#include "wisp/error.hpp"

namespace {

const std::filesystem::path& dir() {
  static const std::filesystem::path d = [] {
    auto p = std::filesystem::temp_directory_path() /
             ("wisp_fuzz_config_" + std::to_string(::getpid()));
    std::filesystem::create_directories(p);
    return p;
  }();
  return d;
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  std::vector<std::string> parts(1);
  for (size_t i = 0; i < size; ++i) {
    if (data[i] == 0 && parts.size() < 4) parts.emplace_back();
    else parts.back().push_back(static_cast<char>(data[i]));
  }
  parts.resize(4);
  const char* names[3] = {"main.yaml", "a.yaml", "b.yaml"};
  for (int i = 0; i < 3; ++i) std::ofstream(dir() / names[i], std::ios::binary) << parts[i];
  try {
    wisp::ConfigNode root = wisp::load_config_file((dir() / "main.yaml").string());
    size_t start = 0;
    const std::string& sets = parts[3];
    while (start < sets.size()) {
      const size_t end = std::min(sets.find('\n', start), sets.size());
      wisp::apply_override(root, sets.substr(start, end - start));
      start = end + 1;
    }
    (void)wisp::to_yaml(root);
    // Each top-level scalar read as a string and as a path, as plugins do: `${...}`
    // references are expanded then.
    auto shared = std::make_shared<const wisp::ConfigNode>(root);
    const wisp::Config top(shared, shared.get(), "", 1);
    if (shared->is_map())
      for (const auto& [key, node] : shared->entries) {
        if (!node.is_scalar()) continue;
        try {
          (void)top.get_string(key);
          (void)top.get_path(key);
        } catch (const wisp::ConfigError&) {
        }
      }
  } catch (const wisp::ConfigError&) {
  }
  return 0;
}
