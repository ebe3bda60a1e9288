#include "provenance.hpp"
#include "outputs/json_text.hpp"

#include <openssl/evp.h>

#include <memory>
#include <nlohmann/json.hpp>

#include "wisp/error.hpp"
#include "wisp/version.hpp"

// Set on this file by core/CMakeLists.txt; the fallback keeps other builds compiling.
#ifndef WISP_GIT_COMMIT
#define WISP_GIT_COMMIT "unknown"
#endif

namespace wisp {
namespace {

std::string compiler() {
#if defined(__clang__)
  return std::string("clang ") + __clang_version__;
#elif defined(__GNUC__)
  return std::string("gcc ") + __VERSION__;
#else
  return "unknown";
#endif
}

nlohmann::json plugins_json(const RunRecord& record) {
  nlohmann::json plugins = nlohmann::json::array();
  for (const PluginInstanceInfo& p : record.plugins)
    plugins.push_back({{"instance", p.instance},
                       {"type", p.type},
                       {"version", p.version},
                       {"kind", to_string(p.kind)},
                       {"file", p.file}});
  return plugins;
}

}  // namespace

std::string wisp_git_commit() { return WISP_GIT_COMMIT; }

std::string sha256_hex(const std::string& bytes) {
  const std::unique_ptr<EVP_MD_CTX, decltype(&EVP_MD_CTX_free)> context(EVP_MD_CTX_new(),
                                                                        &EVP_MD_CTX_free);
  unsigned char digest[EVP_MAX_MD_SIZE];
  unsigned int length = 0;
  if (!context || EVP_DigestInit_ex(context.get(), EVP_sha256(), nullptr) != 1 ||
      EVP_DigestUpdate(context.get(), bytes.data(), bytes.size()) != 1 ||
      EVP_DigestFinal_ex(context.get(), digest, &length) != 1)
    throw Error("OpenSSL could not compute a SHA-256 digest", kExitFailure);
  static const char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned int i = 0; i < length; ++i) {
    hex += kHex[digest[i] >> 4];
    hex += kHex[digest[i] & 0xf];
  }
  return hex;
}

std::string provenance_json(const RunRecord& record) {
  nlohmann::json doc;
  doc["run_name"] = record.name;
  doc["config_path"] = record.config_path;
  doc["config_sha256"] = sha256_hex(record.config_yaml);
  doc["config"] = record.config_yaml;
  doc["overrides"] = record.overrides;
  doc["command_line"] = record.command_line;
  doc["seed"] = record.seed;
  doc["plugins"] = plugins_json(record);
  doc["wisp_version"] = WISP_VERSION_STRING;
  doc["api_version"] = WISP_API_VERSION;
  doc["git_commit"] = wisp_git_commit();
  doc["compiler"] = compiler();
  // Replace, not throw, on bytes that are not UTF-8 (a config in Latin-1, say).
  return json_text(doc) + "\n";
}

}  // namespace wisp
