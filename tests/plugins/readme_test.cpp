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
    // The plugin's name is the one its CMakeLists gives wisp_add_plugin() (usually the
    // folder's name; plugins/ekf_baseline builds `ekf`).
    std::stringstream cmake;
    cmake << std::ifstream(entry.path() / "CMakeLists.txt").rdbuf();
    const std::string text_cmake = cmake.str();
    const size_t at = text_cmake.find("wisp_add_plugin(");
    ASSERT_NE(at, std::string::npos) << entry.path() << " has no wisp_add_plugin()";
    const size_t start = at + std::string("wisp_add_plugin(").size();
    const std::string name =
        text_cmake.substr(start, text_cmake.find_first_of(" \t\n)", start) - start);
    // An optional plugin (its CMakeLists returns early, e.g. ros_bridge without
    // WISP_WITH_ROS) that this configuration did not build has nothing to check.
    if (text_cmake.find("return()") != std::string::npos &&
        !fs::exists(fs::path(WISP_BUILD_PLUGIN_DIR) / ("wisp_plugin_" + name + ".so")))
      continue;
    const fs::path readme = entry.path() / "README.md";
    ASSERT_TRUE(fs::exists(readme)) << entry.path() << " has no README.md";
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
    ASSERT_NE(plugin, nullptr) << entry.path() << " builds no plugin named " << name;
    const Schema schema = plugin->descriptor->schema();
    for (const KeySpec& k : schema.keys())
      EXPECT_NE(text.str().find("`" + k.key + "`"), std::string::npos)
          << readme << " does not document key '" << k.key << "'";
    ++checked;
  }
  EXPECT_GE(checked, 3u);
}

}  // namespace
}  // namespace wisp
