#pragma once
// Helpers of the dataset-reader tests: load a Source plugin from the build tree with a YAML
// section, drain it, and check that bad input fails with a DataError naming file:line.
#include <gtest/gtest.h>

#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "e2e/wisp_cli.hpp"
#include "loader.hpp"
#include "wisp/error.hpp"
#include "wisp/source.hpp"

namespace wisp::test {

/// A source instance together with the loader that found it.
struct LoadedSource {
  std::unique_ptr<PluginLoader> loader;
  PluginHandle<Source> source;
  Source* operator->() const { return source.get(); }
};

/// Creates plugin `name` from YAML text (validated against its schema, defaults filled in).
inline LoadedSource make_source(const std::string& name, const std::string& yaml) {
  LoadedSource s;
  s.loader = std::make_unique<PluginLoader>(std::vector<std::string>{WISP_BUILD_PLUGIN_DIR});
  const FoundPlugin& p = s.loader->find(name, PluginKind::kSource);
  ConfigNode n = parse_config_string(yaml, "test.yaml");
  p.descriptor->schema().validate(n, "sources[0]");
  auto root = std::make_shared<ConfigNode>(n);
  s.source = s.loader->create<Source>(p, Config(root, root.get(), "sources[0]", 1));
  return s;
}

inline std::vector<Sample> drain(Source& source) {
  std::vector<Sample> out;
  while (auto s = source.next()) out.push_back(std::move(*s));
  return out;
}

/// Path of a folder of the shared data, or "" when it is absent.
inline std::string data_path(const std::string& sub) {
  const std::string p = std::string(WISP_DATA_DIR) + "/" + sub;
  return std::filesystem::exists(p) ? p : "";
}

#define WISP_REQUIRE_DATA(var, sub)                                              \
  const std::string var = ::wisp::test::data_path(sub);                          \
  if (var.empty()) GTEST_SKIP() << "data folder " << WISP_DATA_DIR << "/" << sub \
                                << " is absent: skipped"

/// The message of the DataError `f` throws (fails the test when it throws nothing or another
/// error).
inline std::string data_error_of(const std::function<void()>& f) {
  try {
    f();
  } catch (const DataError& e) {
    EXPECT_EQ(e.exit_code(), kExitInputData);
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "expected a DataError, got: " << e.what();
    return "";
  }
  ADD_FAILURE() << "expected a DataError, nothing was thrown";
  return "";
}

inline size_t count_stream(const std::vector<Sample>& samples, const std::string& stream) {
  size_t n = 0;
  for (const auto& s : samples) n += s.stream == stream;
  return n;
}

/// Samples are in time order, and at one time every pose comes before the scan.
inline void expect_time_order(const std::vector<Sample>& samples) {
  for (size_t i = 1; i < samples.size(); ++i) {
    ASSERT_LE(samples[i - 1].t, samples[i].t) << "sample " << i;
    if (samples[i - 1].t == samples[i].t && samples[i - 1].as<WifiScan>())
      EXPECT_FALSE(samples[i].as<GroundTruthSample>()) << "a pose after the scan at " << i;
  }
}

}  // namespace wisp::test
