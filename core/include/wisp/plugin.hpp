#pragma once
// The plugin ABI. A plugin is a shared library exporting one descriptor through Boost.DLL:
//
//   class MySource : public wisp::Source { ... static wisp::Schema schema(); ... };
//   WISP_PLUGIN(MySource, wisp::PluginKind::kSource, "my_source", "1.0.0", "what it does")
//
// Lifecycle (as in fuse): the constructor receives the validated Config (initialize), then the
// runtime calls start() before the first sample and stop() after the last. Objects never
// outlive the library that made them: the loader guarantees it.
#include <map>
#include <memory>
#include <string>

#include <Eigen/Core>
#include <boost/dll/alias.hpp>

#include "wisp/config.hpp"
#include "wisp/version.hpp"

namespace wisp {

enum class PluginKind : int { kSource = 0, kSensor = 1, kCodec = 2, kEstimator = 3 };
const char* to_string(PluginKind kind);

/// Named scalar results a plugin reports for metrics.json, e.g. {"scans", 406}.
using Metrics = std::map<std::string, double>;

class Plugin {
 public:
  virtual ~Plugin() = default;
  virtual PluginKind kind() const = 0;
  /// Called once before the first sample.
  virtual void start() {}
  /// Called once after the last sample (also when a run fails midway).
  virtual void stop() {}
  /// Scalars for this plugin's section of metrics.json.
  virtual Metrics metrics() const { return {}; }
};

/// What a plugin library exports. `api_version` must stay the first member: the loader reads it
/// before trusting anything else of the layout.
struct PluginDescriptor {
  int api_version;
  int eigen_max_align_bytes;  ///< EIGEN_MAX_ALIGN_BYTES the plugin was built with
  PluginKind kind;
  const char* name;     ///< the name a YAML file uses (`type: name`): [A-Za-z][A-Za-z0-9_-]*, <= 64 bytes
  const char* version;  ///< the plugin's own version: printable ASCII, <= 64 bytes
  const char* summary;  ///< one line for `wisp plugins`: UTF-8, no control characters, <= 512 bytes
  Schema (*schema)();
  std::unique_ptr<Plugin> (*create)(const Config& config);
};

/// Name of the exported symbol every plugin library defines.
inline constexpr const char* kPluginSymbol = "wisp_plugin_descriptor";

}  // namespace wisp

/// Exports `Class` (constructible from `const wisp::Config&`, with a static `schema()`) as the
/// plugin of this shared library. Use once per library, at global scope.
#define WISP_PLUGIN(Class, Kind, Name, Version, Summary)                                   \
  namespace {                                                                             \
  const ::wisp::PluginDescriptor* wisp_plugin_descriptor_impl() {                         \
    static const ::wisp::PluginDescriptor descriptor{                                     \
        WISP_API_VERSION, EIGEN_MAX_ALIGN_BYTES, Kind, Name, Version, Summary, &Class::schema,                   \
        [](const ::wisp::Config& c) -> std::unique_ptr<::wisp::Plugin> {                  \
          return std::make_unique<Class>(c);                                              \
        }};                                                                               \
    return &descriptor;                                                                   \
  }                                                                                       \
  }                                                                                       \
  BOOST_DLL_ALIAS(wisp_plugin_descriptor_impl, wisp_plugin_descriptor)
