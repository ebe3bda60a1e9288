#include "loader.hpp"

#include <dlfcn.h>

#include <algorithm>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <filesystem>
#include <set>
#include <sstream>
#include <utility>

#include <boost/dll/runtime_symbol_info.hpp>

#include "graph/graph_estimator.hpp"
#include "plugin_descriptor_check.hpp"
#include "wisp/error.hpp"
#include "wisp/limits.hpp"

namespace wisp {
namespace fs = std::filesystem;

const char* to_string(PluginKind kind) {
  switch (kind) {
    case PluginKind::kSource: return "source";
    case PluginKind::kSensor: return "sensor";
    case PluginKind::kCodec: return "codec";
    case PluginKind::kEstimator: return "estimator";
  }
  return "unknown";
}

std::string plugin_file_name(const std::string& name) { return "wisp_plugin_" + name + ".so"; }

const std::vector<const PluginDescriptor*>& builtin_plugins() {
  static const std::vector<const PluginDescriptor*> builtins{&graph_estimator_descriptor()};
  return builtins;
}

namespace {

std::vector<std::string> split_path_list(const char* text) {
  std::vector<std::string> out;
  if (!text) return out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ':'))
    if (!item.empty()) out.push_back(item);
  return out;
}

// The folders next to the running executable, so a build tree or an install works wherever
// it was moved to; the compiled-in paths come after as a fallback.
std::vector<std::string> default_paths() {
  std::vector<std::string> out;
  boost::system::error_code ec;
  const auto exe = boost::dll::program_location(ec);
  if (!ec) {
    const fs::path dir = fs::path(exe.string()).parent_path();
    out.push_back((dir / "plugins").string());
    out.push_back((dir.parent_path() / "lib" / "wisp" / "plugins").string());
  }
#ifdef WISP_BUILD_PLUGIN_DIR
  out.push_back(WISP_BUILD_PLUGIN_DIR);
#endif
#ifdef WISP_INSTALL_PLUGIN_DIR
  out.push_back(WISP_INSTALL_PLUGIN_DIR);
#endif
  return out;
}

void check_descriptor(const PluginDescriptor* d, const std::string& file) {
  const std::string problem = descriptor_problem(d);
  if (!problem.empty()) throw PluginError(file + ": " + problem);
}

// schema and create are called later; all that can be known of them without a call is whether
// they point into a loaded library at all (a wild pointer points into none).
void check_function_addresses(const PluginDescriptor* d, const std::string& file) {
  const std::pair<const void*, const char*> functions[] = {
      {reinterpret_cast<const void*>(d->schema), "schema"},
      {reinterpret_cast<const void*>(d->create), "create"}};
  for (const auto& [address, field] : functions) {
    Dl_info info{};
    if (::dladdr(address, &info) == 0)
      throw PluginError(file + ": the plugin's descriptor has a " + field +
                        " function that lies in no loaded library (a wild pointer)");
  }
}

// Why dlopen refused `file`, in words: boost reports every failure as "Bad file descriptor".
std::string load_failure(const std::string& file) {
  char magic[4] = {};
  std::ifstream in(file, std::ios::binary);
  in.read(magic, sizeof magic);
  if (in.gcount() < 4 || std::memcmp(magic, "\x7f" "ELF", 4) != 0)
    return "not a shared library (expected an ELF file, found no ELF header)";
  const char* reason = ::dlerror();
  return reason ? reason : "the dynamic loader refused it";
}

}  // namespace

PluginLoader::PluginLoader(std::vector<std::string> extra_paths) {
  // OpenCV's image decoders read their pixel limit from the environment once, when its
  // imgcodecs library is loaded, which is when the first plugin linking it is: set it before
  // any plugin is loaded (a user's own value is kept).
  ::setenv("OPENCV_IO_MAX_IMAGE_PIXELS", std::to_string(kMaxImagePixels).c_str(), 0);
  std::set<std::string> seen;
  auto add = [&](const std::string& p) {
    if (seen.insert(p).second) search_paths_.push_back(p);
  };
  for (const auto& p : extra_paths) add(p);
  for (const auto& p : split_path_list(std::getenv("WISP_PLUGIN_PATH"))) add(p);
  for (const auto& p : default_paths()) add(p);
}

FoundPlugin PluginLoader::load_file(const std::string& file) const {
  // dlopen would block on a FIFO until a writer came (discover() meets any file named like a
  // plugin); a missing file is left to dlopen's own message.
  const std::string problem = input_file_problem(file, UINT64_MAX);
  if (!problem.empty() && problem.rfind("cannot open", 0) != 0)
    throw PluginError(file + ": " + problem + " (a plugin library)");
  auto library = std::make_shared<boost::dll::shared_library>();
  boost::system::error_code ec;
  library->load(file, boost::dll::load_mode::rtld_now | boost::dll::load_mode::rtld_local, ec);
  if (ec) throw PluginError(file + ": cannot load shared library: " + load_failure(file));
  if (!library->has(kPluginSymbol)) {
    throw PluginError(file + ": not a wisp plugin: it exports no symbol '" +
                      std::string(kPluginSymbol) + "' (define it with WISP_PLUGIN(...))");
  }
  using DescriptorFn = const PluginDescriptor*();
  const PluginDescriptor* d = nullptr;
  try {
    // The symbol is a variable holding the function's address (BOOST_DLL_ALIAS); a null one
    // would be called as address 0.
    DescriptorFn* fn = library->get<DescriptorFn*>(kPluginSymbol);
    if (fn == nullptr)
      throw PluginError(file + ": the plugin's symbol '" + std::string(kPluginSymbol) +
                        "' is null (expected the address of its descriptor function)");
    d = fn();
  } catch (const PluginError&) {
    throw;
  } catch (const std::exception& e) {
    throw PluginError(file + ": cannot read the plugin descriptor: " + e.what());
  }
  check_descriptor(d, file);
  check_function_addresses(d, file);
  return {d, std::move(library), file};
}

const FoundPlugin& PluginLoader::find(const std::string& name, PluginKind kind) {
  const FoundPlugin* found = nullptr;
  for (const auto& p : loaded_)
    if (p.descriptor->name == name) found = &p;  // a kind mismatch is reported below
  for (const PluginDescriptor* d : builtin_plugins())
    if (!found && d->name == name) {
      loaded_.push_back({d, nullptr, "built-in"});
      found = &loaded_.back();
      break;
    }
  std::vector<std::string> tried;
  if (!found) {
    for (const auto& dir : search_paths_) {
      const fs::path candidate = fs::path(dir) / plugin_file_name(name);
      tried.push_back(candidate.string());
      std::error_code ec;
      if (!fs::is_regular_file(candidate, ec)) continue;
      FoundPlugin p = load_file(candidate.string());
      if (p.descriptor->name != name) {
        throw PluginError(candidate.string() + ": file name says plugin '" + name +
                          "' but the library declares itself '" + p.descriptor->name + "'");
      }
      loaded_.push_back(std::move(p));
      found = &loaded_.back();
      break;
    }
  }
  if (!found) {
    std::ostringstream msg;
    msg << "plugin '" << name << "' (" << to_string(kind) << ") not found; searched:";
    for (const auto& t : tried) msg << "\n  " << t;
    // Suggest a near miss among the plugins that exist.
    std::string best;
    size_t best_d = 3;
    for (const auto& p : discover()) {
      const size_t d = edit_distance(name, p.descriptor->name);
      if (d < best_d && p.descriptor->kind == kind) {
        best_d = d;
        best = p.descriptor->name;
      }
    }
    if (!best.empty()) msg << "\ndid you mean '" << best << "'?";
    msg << "\n(add folders with `plugin_path:` in the YAML or $WISP_PLUGIN_PATH; "
           "`wisp plugins` lists what is found)";
    throw PluginError(msg.str());
  }
  if (found->descriptor->kind != kind) {
    auto article = [](PluginKind k) { return k == PluginKind::kEstimator ? "an " : "a "; };
    throw PluginError("plugin '" + name + "' (" + found->file + ") is " +
                      article(found->descriptor->kind) + to_string(found->descriptor->kind) +
                      " plugin, but this place expects " + article(kind) + to_string(kind) +
                      " plugin");
  }
  return *found;
}

std::vector<FoundPlugin> PluginLoader::discover(std::vector<std::string>* errors) const {
  std::vector<FoundPlugin> out;
  std::set<std::string> names;
  for (const PluginDescriptor* d : builtin_plugins()) {
    out.push_back({d, nullptr, "built-in"});
    names.insert(d->name);
  }
  const std::string prefix = "wisp_plugin_";
  for (const auto& dir : search_paths_) {
    std::error_code ec;
    if (!fs::is_directory(dir, ec)) continue;
    std::vector<fs::path> files;
    for (const auto& entry : fs::directory_iterator(dir, ec)) {
      const std::string fname = entry.path().filename().string();
      if (fname.rfind(prefix, 0) == 0 && entry.path().extension() == ".so")
        files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());  // directory order is not deterministic
    for (const auto& f : files) {
      try {
        FoundPlugin p = load_file(f.string());
        if (names.insert(p.descriptor->name).second) out.push_back(std::move(p));
      } catch (const PluginError& e) {
        if (errors) errors->push_back(e.what());
      }
    }
  }
  return out;
}

void PluginLoader::throw_bad_object(const FoundPlugin& plugin) {
  throw PluginError(plugin.file + ": plugin '" + plugin.descriptor->name +
                    "' created no object, or one of another kind than its descriptor says");
}

}  // namespace wisp
