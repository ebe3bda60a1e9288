#pragma once
// The simulator source made through the loader from a YAML string, as the sim tests need it.
#include <memory>
#include <string>

#include "loader.hpp"
#include "wisp/source.hpp"

namespace wisp::test {

/// The shipped world files.
inline const std::string kWorlds = std::string(WISP_SOURCE_DIR) + "/config/worlds/";

/// A sim source configured by `yaml` (validated against the plugin's schema) with run seed
/// `seed`.
inline PluginHandle<Source> make_sim(PluginLoader& loader, const std::string& yaml,
                                     uint64_t seed = 1) {
  auto root = std::make_shared<ConfigNode>(parse_config_string(yaml, "sim_test.yaml"));
  const FoundPlugin& p = loader.find("sim", PluginKind::kSource);
  p.descriptor->schema().validate(*root, "sim");
  return loader.create<Source>(p, Config(root, root.get(), "sim", seed));
}

}  // namespace wisp::test
