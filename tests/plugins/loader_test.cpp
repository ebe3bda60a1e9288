// The plugin loader: search order, ABI checks, kind checks, and the messages a user sees.
#include <gtest/gtest.h>

#include <cstdlib>

#include "loader.hpp"
#include "wisp/error.hpp"
#include "wisp/source.hpp"

namespace wisp {
namespace {

std::string message_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const PluginError& e) {
    return e.what();
  }
  return "";
}

TEST(Loader, FindsBuildTreePluginsAndBuiltins) {
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  const FoundPlugin& sim = loader.find("sim", PluginKind::kSource);
  EXPECT_EQ(std::string(sim.descriptor->name), "sim");
  EXPECT_NE(sim.file.find("wisp_plugin_sim.so"), std::string::npos);
  const FoundPlugin& graph = loader.find("graph", PluginKind::kEstimator);
  EXPECT_EQ(graph.file, "built-in");
  // A second find returns the same loaded library.
  EXPECT_EQ(&loader.find("sim", PluginKind::kSource), &sim);
}

TEST(Loader, NotFoundListsEverySearchedPath) {
  PluginLoader loader({"/nonexistent/a", WISP_BUILD_PLUGIN_DIR});
  const std::string msg = message_of([&] { loader.find("nosuch", PluginKind::kSensor); });
  EXPECT_NE(msg.find("plugin 'nosuch' (sensor) not found"), std::string::npos) << msg;
  EXPECT_NE(msg.find("/nonexistent/a/wisp_plugin_nosuch.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find(std::string(WISP_BUILD_PLUGIN_DIR) + "/wisp_plugin_nosuch.so"),
            std::string::npos)
      << msg;
}

TEST(Loader, NearMissSuggestsTheRealName) {
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  const std::string msg = message_of([&] { loader.find("odometri", PluginKind::kSensor); });
  EXPECT_NE(msg.find("did you mean 'odometry'?"), std::string::npos) << msg;
}

TEST(Loader, RefusesAnotherApiVersionNamingBothVersions) {
  PluginLoader loader({WISP_TEST_PLUGIN_DIR});
  const std::string msg = message_of([&] { loader.find("wrong_api", PluginKind::kSource); });
  EXPECT_NE(msg.find("wisp_plugin_wrong_api.so"), std::string::npos) << msg;
  EXPECT_NE(msg.find("API version " + std::to_string(WISP_API_VERSION + 998)),
            std::string::npos)
      << msg;
  EXPECT_NE(msg.find("this wisp has API version " + std::to_string(WISP_API_VERSION)),
            std::string::npos)
      << msg;
}

TEST(Loader, RefusesALibraryWithoutTheFactorySymbol) {
  PluginLoader loader({WISP_TEST_PLUGIN_DIR});
  const std::string msg = message_of([&] { loader.find("no_symbol", PluginKind::kSource); });
  EXPECT_NE(msg.find("not a wisp plugin"), std::string::npos) << msg;
  EXPECT_NE(msg.find("wisp_plugin_descriptor"), std::string::npos) << msg;
}

TEST(Loader, RefusesAPluginOfAnotherKind) {
  PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  const std::string msg = message_of([&] { loader.find("odometry", PluginKind::kEstimator); });
  EXPECT_NE(msg.find("is a sensor plugin"), std::string::npos) << msg;
  EXPECT_NE(msg.find("expects an estimator plugin"), std::string::npos) << msg;
}

TEST(Loader, EnvironmentPathComesAfterYamlPaths) {
  ::setenv("WISP_PLUGIN_PATH", "/env/one:/env/two", 1);
  PluginLoader loader({"/yaml/first"});
  ::unsetenv("WISP_PLUGIN_PATH");
  const auto& paths = loader.search_paths();
  ASSERT_GE(paths.size(), 3u);
  EXPECT_EQ(paths[0], "/yaml/first");
  EXPECT_EQ(paths[1], "/env/one");
  EXPECT_EQ(paths[2], "/env/two");
}

TEST(Loader, DiscoverReportsBrokenLibrariesWithoutFailing) {
  PluginLoader loader({WISP_TEST_PLUGIN_DIR, WISP_BUILD_PLUGIN_DIR});
  std::vector<std::string> errors;
  const auto found = loader.discover(&errors);
  bool has_sim = false;
  for (const auto& p : found) has_sim |= std::string(p.descriptor->name) == "sim";
  EXPECT_TRUE(has_sim);
  EXPECT_GE(errors.size(), 2u);  // wrong_api and no_symbol
}

TEST(Loader, HostileLibrariesAreRefusedByFileNeverCalled) {
  const std::string dir = std::string(WISP_TEST_PLUGIN_DIR) + "/hostile";
  PluginLoader loader({dir});
  std::vector<std::string> errors;
  loader.discover(&errors);
  // bad_kind, null_descriptor, null_fields, null_name, null_symbol
  EXPECT_EQ(errors.size(), 5u);
  for (const auto& e : errors) EXPECT_NE(e.find(dir + "/wisp_plugin_"), std::string::npos) << e;
  const std::string msg = message_of([&] { loader.find("null_symbol", PluginKind::kSource); });
  EXPECT_NE(msg.find("wisp_plugin_null_symbol.so: the plugin's symbol"), std::string::npos) << msg;
}

TEST(Loader, HandleKeepsTheLibraryAliveLongerThanTheObject) {
  PluginHandle<Source> handle;
  {
    PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
    const FoundPlugin& sim = loader.find("sim", PluginKind::kSource);
    ConfigNode node;
    node.kind = ConfigNode::Kind::kMap;
    sim.descriptor->schema().validate(node, "sources[0]");
    auto root = std::make_shared<ConfigNode>(node);
    handle = loader.create<Source>(sim, Config(root, root.get(), "sources[0]", 1));
  }
  // The loader is gone; the library must still be mapped for the object's code to run.
  ASSERT_TRUE(handle);
  EXPECT_FALSE(handle->streams().empty());
  EXPECT_TRUE(handle->next().has_value());
}

}  // namespace
}  // namespace wisp
