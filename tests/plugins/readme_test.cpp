// Every plugin folder documents every key its schema declares, so the README cannot drift
// from the code (regenerate the table with `wisp config explain NAME --markdown`).
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "loader.hpp"

namespace wisp {
namespace {

namespace fs = std::filesystem;

TEST(PluginReadme, EveryShippedPluginDocumentsEveryKey) {
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  size_t checked = 0;
  for (const auto& entry : fs::directory_iterator(fs::path(WISP_SOURCE_DIR) / "plugins")) {
    if (!fs::exists(entry.path() / "CMakeLists.txt")) continue;
    const std::string name = entry.path().filename().string();
    const fs::path readme = entry.path() / "README.md";
    ASSERT_TRUE(fs::exists(readme)) << "plugins/" << name << " has no README.md";
    std::stringstream text;
    text << std::ifstream(readme).rdbuf();
    const FoundPlugin* plugin = nullptr;
    for (PluginKind kind : {PluginKind::kSource, PluginKind::kSensor, PluginKind::kCodec,
                            PluginKind::kEstimator}) {
      try {
        plugin = &loader.find(name, kind);
        break;
      } catch (const std::exception&) {
      }
    }
    ASSERT_NE(plugin, nullptr) << "plugins/" << name << " builds no plugin named " << name;
    const Schema schema = plugin->descriptor->schema();
    for (const KeySpec& k : schema.keys())
      EXPECT_NE(text.str().find("`" + k.key + "`"), std::string::npos)
          << "plugins/" << name << "/README.md does not document key '" << k.key << "'";
    ++checked;
  }
  EXPECT_GE(checked, 3u);
}

}  // namespace
}  // namespace wisp
