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

/// One loader for the whole test program: a DataError thrown by a plugin has its vtable in the
/// plugin's library, which must stay loaded until the error is caught.
inline PluginLoader& shared_loader() {
  static PluginLoader loader({WISP_BUILD_PLUGIN_DIR});
  return loader;
}

/// A source instance (it keeps its library loaded).
struct LoadedSource {
  PluginHandle<Source> source;
  Source* operator->() const { return source.get(); }
};

/// Creates plugin `name` of `kind` from YAML text (validated against its schema as section
/// `section`, defaults filled in), with instance seed `seed`.
template <typename T>
PluginHandle<T> make_plugin(const std::string& name, PluginKind kind, const std::string& yaml,
                            const std::string& section, uint64_t seed = 1) {
  const FoundPlugin& p = shared_loader().find(name, kind);
  ConfigNode n = parse_config_string(yaml.empty() ? "{}" : yaml, "test.yaml");
  p.descriptor->schema().validate(n, section);
  auto root = std::make_shared<ConfigNode>(n);
  return shared_loader().create<T>(p, Config(root, root.get(), section, seed));
}

/// Creates source plugin `name` from YAML text.
inline LoadedSource make_source(const std::string& name, const std::string& yaml) {
  return {make_plugin<Source>(name, PluginKind::kSource, yaml, "sources[0]")};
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

/// Samples are in time order, and every scan comes right after its pose: walking back from a
/// scan over samples of the same time reaches a pose before another scan. (Two log rows may
/// share a time: pose, scan, pose, scan is fine.)
inline void expect_time_order(const std::vector<Sample>& samples, bool with_poses = true) {
  for (size_t i = 1; i < samples.size(); ++i) ASSERT_LE(samples[i - 1].t, samples[i].t) << i;
  if (!with_poses) return;
  for (size_t i = 0; i < samples.size(); ++i) {
    if (!samples[i].as<WifiScan>()) continue;
    bool posed = false;
    for (size_t j = i; j-- > 0 && samples[j].t == samples[i].t && !samples[j].as<WifiScan>();)
      posed = posed || samples[j].as<GroundTruthSample>();
    ASSERT_TRUE(posed) << "scan " << i << " at t=" << samples[i].t << " has no pose before it";
  }
}

}  // namespace wisp::test
