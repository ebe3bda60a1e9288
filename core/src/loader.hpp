#pragma once
// Finds plugins by name, loads their shared libraries through Boost.DLL, checks their ABI and
// creates instances. Every instance holds a reference to its library, so a library is never
// unloaded while an object it made is alive.
#include <deque>
#include <memory>
#include <string>
#include <vector>

#include <boost/dll/shared_library.hpp>

#include "wisp/plugin.hpp"

namespace wisp {

/// A plugin found on disk (or built into core).
struct FoundPlugin {
  const PluginDescriptor* descriptor = nullptr;
  std::shared_ptr<boost::dll::shared_library> library;  ///< null for built-ins
  std::string file;                                      ///< path, or "built-in"
};

/// An instance together with the library that made it; destroys the object first.
template <typename T>
class PluginHandle {
 public:
  PluginHandle() = default;
  PluginHandle(std::unique_ptr<T> object, std::shared_ptr<boost::dll::shared_library> library)
      : library_(std::move(library)), object_(std::move(object)) {}
  PluginHandle(PluginHandle&&) noexcept = default;
  PluginHandle& operator=(PluginHandle&& other) noexcept {
    object_ = std::move(other.object_);  // old object dies before its library reference
    library_ = std::move(other.library_);
    return *this;
  }
  ~PluginHandle() { object_.reset(); }

  T* get() const { return object_.get(); }
  T* operator->() const { return object_.get(); }
  T& operator*() const { return *object_; }
  explicit operator bool() const { return static_cast<bool>(object_); }

 private:
  std::shared_ptr<boost::dll::shared_library> library_;  // declared first: destroyed last
  std::unique_ptr<T> object_;
};

/// File name of the library of plugin `name`: wisp_plugin_<name>.so.
std::string plugin_file_name(const std::string& name);

class PluginLoader {
 public:
  /// `extra_paths` (from the YAML `plugin_path:`) are searched first, then $WISP_PLUGIN_PATH
  /// (colon-separated), then the build tree and the install prefix.
  explicit PluginLoader(std::vector<std::string> extra_paths = {});

  /// The folders searched, in order (existing or not).
  const std::vector<std::string>& search_paths() const { return search_paths_; }

  /// Finds and loads plugin `name` of kind `kind`. Throws PluginError when it is not found
  /// (listing the paths searched), not a wisp plugin, of another API version or alignment, or
  /// of another kind.
  const FoundPlugin& find(const std::string& name, PluginKind kind);

  /// Loads the library at `file` and checks its descriptor (no name or kind check).
  FoundPlugin load_file(const std::string& file) const;

  /// Every plugin in the search paths and the built-ins, first occurrence of a name winning.
  /// Libraries that fail to load are reported in `errors` instead.
  std::vector<FoundPlugin> discover(std::vector<std::string>* errors = nullptr) const;

  /// Creates an instance of `plugin` with `config`.
  template <typename T>
  PluginHandle<T> create(const FoundPlugin& plugin, const Config& config) const {
    // A plugin made outside a run (a tool, a test) still logs under its own name.
    std::unique_ptr<Plugin> object = plugin.descriptor->create(
        config.has_logger() ? config
                            : config.with_logger(std::make_shared<const Logger>(
                                  stderr_log_sink(), plugin.descriptor->name, LogLevel::kWarning)));
    // The kind was checked against the descriptor; the object's kind() is checked too, so a
    // descriptor that lies cannot make us cast to the wrong class.
    if (!object || object->kind() != plugin.descriptor->kind)
      throw_bad_object(plugin);
    return PluginHandle<T>(std::unique_ptr<T>(static_cast<T*>(object.release())),
                           plugin.library);
  }

 private:
  [[noreturn]] static void throw_bad_object(const FoundPlugin& plugin);

  std::vector<std::string> search_paths_;
  std::deque<FoundPlugin> loaded_;  // deque: references stay valid as it grows
};

/// The plugins compiled into core (the graph estimator).
const std::vector<const PluginDescriptor*>& builtin_plugins();

}  // namespace wisp
