// The plugin loader: search order, ABI checks, kind checks, and the messages a user sees.
#include <gtest/gtest.h>

#include <cstdlib>
#include <vector>

#include "loader.hpp"
#include "plugin_descriptor_check.hpp"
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
  // bad_kind, bad_name, null_descriptor, null_fields, null_name, null_symbol, wild_create
  ASSERT_EQ(errors.size(), 7u);
  for (const auto& e : errors) EXPECT_NE(e.find(dir + "/wisp_plugin_"), std::string::npos) << e;
  // discover() sorts by file name.
  EXPECT_EQ(errors[1], dir + "/wisp_plugin_bad_name.so: the plugin's name starts with '.', "
                             "expected a letter");
  EXPECT_EQ(errors[3], dir + "/wisp_plugin_null_fields.so: the plugin's descriptor is "
                             "incomplete: no version, schema, create (name, version, schema and "
                             "create are required)");
  EXPECT_EQ(errors[6], dir + "/wisp_plugin_wild_create.so: the plugin's descriptor has a create "
                             "function that lies in no loaded library (a wild pointer)");
  const std::string msg = message_of([&] { loader.find("null_symbol", PluginKind::kSource); });
  EXPECT_NE(msg.find("wisp_plugin_null_symbol.so: the plugin's symbol"), std::string::npos) << msg;
}

// descriptor_problem() alone, on descriptors made here (tests/fuzz/ drives it with bytes).
Schema no_schema() { return {}; }
std::unique_ptr<Plugin> no_plugin(const Config&) { return nullptr; }
PluginDescriptor good_descriptor() {
  return {WISP_API_VERSION, EIGEN_MAX_ALIGN_BYTES, PluginKind::kSensor, "my_sensor-2", "1.0.0",
          "ORB features → relative poses (a UTF-8 summary)", &no_schema, &no_plugin};
}

TEST(DescriptorCheck, AcceptsAWellFormedDescriptorAndANullSummary) {
  PluginDescriptor d = good_descriptor();
  EXPECT_EQ(descriptor_problem(&d), "");
  d.summary = nullptr;
  EXPECT_EQ(descriptor_problem(&d), "");
}

TEST(DescriptorCheck, NamesWhatIsWrongWithEachField) {
  auto problem = [](auto change) {
    PluginDescriptor d = good_descriptor();
    change(d);
    return descriptor_problem(&d);
  };
  const std::string kSummary = "the plugin's summary is not UTF-8 text without control characters: ";
  EXPECT_EQ(descriptor_problem(nullptr), "the plugin's descriptor function returned null");
  EXPECT_EQ(problem([](PluginDescriptor& d) { d.kind = static_cast<PluginKind>(-1); }),
            "the plugin's descriptor has kind -1, expected 0-3 (source, sensor, codec or "
            "estimator)");
  EXPECT_EQ(problem([](PluginDescriptor& d) { d.name = ""; }), "the plugin's name is empty");
  EXPECT_EQ(problem([](PluginDescriptor& d) { d.name = "7scenes"; }),
            "the plugin's name starts with '7', expected a letter");
  EXPECT_EQ(problem([](PluginDescriptor& d) { d.name = "a/b"; }),
            "the plugin's name has '/' at offset 1, expected only letters, digits, '_' and '-' "
            "(it becomes a file name and a YAML value)");
  EXPECT_EQ(problem([](PluginDescriptor& d) { d.version = "1.0\n"; }),
            "the plugin's version has byte 0x0A at offset 3, expected printable ASCII");
  EXPECT_EQ(problem([](PluginDescriptor& d) { d.summary = "red \x1b[31m"; }),
            kSummary + "control character byte 0x1B at offset 4");
  EXPECT_EQ(problem([](PluginDescriptor& d) { d.summary = "C1 \xc2\x9b"; }),
            kSummary + "control character U+009B at offset 3");
  EXPECT_EQ(problem([](PluginDescriptor& d) { d.summary = "latin-1 caf\xe9"; }),
            kSummary + "the UTF-8 sequence at offset 11 is cut short");
  EXPECT_EQ(problem([](PluginDescriptor& d) { d.summary = "overlong \xc0\xaf"; }),
            kSummary + "byte 0xC0 at offset 9 starts no UTF-8 sequence");
  EXPECT_EQ(problem([](PluginDescriptor& d) { d.summary = "surrogate \xed\xa0\x80"; }),
            kSummary + "the UTF-8 sequence at offset 10 encodes a UTF-16 surrogate (U+D800)");
}

TEST(DescriptorCheck, AStringWithoutItsNulIsReadOnlyToItsLimit) {
  // 65 bytes, no NUL: the check may read all of them and must read no further (ASan builds
  // would catch the overread; here the buffer's end is where its own data ends).
  const std::vector<char> name(kMaxPluginNameBytes + 1, 'a');
  PluginDescriptor d = good_descriptor();
  d.name = name.data();
  EXPECT_EQ(descriptor_problem(&d),
            "the plugin's name is longer than 64 bytes (or not NUL-terminated)");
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
