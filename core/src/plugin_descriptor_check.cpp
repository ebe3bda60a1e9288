#include "plugin_descriptor_check.hpp"

#include <cstdint>
#include <cstring>
#include <string_view>
#include <utility>

namespace wisp {
namespace {

// The length of `s` if a NUL comes within `max` bytes, else max + 1; never reads past
// s[max], so a string without its terminator is caught at the limit.
size_t bounded_length(const char* s, size_t max) { return ::strnlen(s, max + 1); }

bool is_ascii_letter(char c) { return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z'); }
bool is_ascii_digit(char c) { return c >= '0' && c <= '9'; }

const char kHex[] = "0123456789ABCDEF";

// Byte `c` as the messages show it: 'x' when printable ASCII, else byte 0xNN.
std::string show_byte(unsigned char c) {
  if (c >= 0x20 && c < 0x7f) return std::string("'") + static_cast<char>(c) + "'";
  return std::string("byte 0x") + kHex[c >> 4] + kHex[c & 15];
}

std::string code_point(uint32_t cp) {
  std::string out = "U+";
  for (int shift = cp > 0xffff ? 20 : 12; shift >= 0; shift -= 4) out += kHex[(cp >> shift) & 15];
  return out;
}

// "" when `s` is well-formed UTF-8 (RFC 3629: no overlong forms, no surrogates, nothing past
// U+10FFFF) without control characters (C0, DEL, C1: a terminal acts on them), else what and
// where. nlohmann::json refuses to write ill-formed UTF-8, and `wisp plugins --json` writes it.
std::string utf8_text_problem(std::string_view s) {
  for (size_t i = 0; i < s.size();) {
    const auto b = static_cast<unsigned char>(s[i]);
    const std::string at = " at offset " + std::to_string(i);
    size_t n = 0;
    uint32_t cp = 0;
    if (b < 0x80) n = 1, cp = b;
    else if (b >= 0xc2 && b <= 0xdf) n = 2, cp = b & 0x1fu;
    else if (b >= 0xe0 && b <= 0xef) n = 3, cp = b & 0x0fu;
    else if (b >= 0xf0 && b <= 0xf4) n = 4, cp = b & 0x07u;
    else return show_byte(b) + at + " starts no UTF-8 sequence";
    if (i + n > s.size()) return "the UTF-8 sequence" + at + " is cut short";
    for (size_t k = 1; k < n; ++k) {
      const auto c = static_cast<unsigned char>(s[i + k]);
      if ((c & 0xc0) != 0x80)
        return show_byte(c) + " at offset " + std::to_string(i + k) +
               " does not continue the UTF-8 sequence" + at;
      cp = (cp << 6) | (c & 0x3fu);
    }
    if ((n == 3 && cp < 0x800) || (n == 4 && (cp < 0x10000 || cp > 0x10ffff)))
      return "the UTF-8 sequence" + at + " is overlong or beyond U+10FFFF";
    if (cp >= 0xd800 && cp <= 0xdfff)
      return "the UTF-8 sequence" + at + " encodes a UTF-16 surrogate (" + code_point(cp) + ")";
    if (cp < 0x20 || (cp >= 0x7f && cp < 0xa0))
      return "control character " + (n == 1 ? show_byte(b) : code_point(cp)) + at;
    i += n;
  }
  return "";
}

std::string name_problem(const char* name) {
  const size_t n = bounded_length(name, kMaxPluginNameBytes);
  if (n == 0) return "the plugin's name is empty";
  if (n > kMaxPluginNameBytes)
    return "the plugin's name is longer than " + std::to_string(kMaxPluginNameBytes) +
           " bytes (or not NUL-terminated)";
  if (!is_ascii_letter(name[0]))
    return "the plugin's name starts with " + show_byte(static_cast<unsigned char>(name[0])) +
           ", expected a letter";
  for (size_t i = 1; i < n; ++i) {
    const char c = name[i];
    if (!is_ascii_letter(c) && !is_ascii_digit(c) && c != '_' && c != '-')
      return "the plugin's name has " + show_byte(static_cast<unsigned char>(c)) + " at offset " +
             std::to_string(i) + ", expected only letters, digits, '_' and '-' (it becomes a "
             "file name and a YAML value)";
  }
  return "";
}

std::string version_problem(const char* version) {
  const size_t n = bounded_length(version, kMaxPluginVersionBytes);
  if (n == 0) return "the plugin's version is empty";
  if (n > kMaxPluginVersionBytes)
    return "the plugin's version is longer than " + std::to_string(kMaxPluginVersionBytes) +
           " bytes (or not NUL-terminated)";
  for (size_t i = 0; i < n; ++i) {
    const auto c = static_cast<unsigned char>(version[i]);
    if (c < 0x20 || c >= 0x7f)
      return "the plugin's version has " + show_byte(c) + " at offset " + std::to_string(i) +
             ", expected printable ASCII";
  }
  return "";
}

std::string summary_problem(const char* summary) {
  const size_t n = bounded_length(summary, kMaxPluginSummaryBytes);
  if (n > kMaxPluginSummaryBytes)
    return "the plugin's summary is longer than " + std::to_string(kMaxPluginSummaryBytes) +
           " bytes (or not NUL-terminated)";
  const std::string p = utf8_text_problem(std::string_view(summary, n));
  return p.empty() ? "" : "the plugin's summary is not UTF-8 text without control characters: " + p;
}

}  // namespace

std::string descriptor_problem(const PluginDescriptor* d) {
  if (!d) return "the plugin's descriptor function returned null";
  if (d->api_version != WISP_API_VERSION) {
    return "plugin built against wisp API version " + std::to_string(d->api_version) +
           ", but this wisp has API version " + std::to_string(WISP_API_VERSION) +
           "; rebuild the plugin against this wisp";
  }
  if (d->eigen_max_align_bytes != EIGEN_MAX_ALIGN_BYTES) {
    return "plugin built with EIGEN_MAX_ALIGN_BYTES=" + std::to_string(d->eigen_max_align_bytes) +
           ", wisp core with " + std::to_string(EIGEN_MAX_ALIGN_BYTES) +
           "; build it with wisp_add_plugin() from the wisp CMake package";
  }
  if (!d->name || !d->version || !d->schema || !d->create) {
    std::string missing;
    const std::pair<bool, const char*> fields[] = {
        {!d->name, "name"}, {!d->version, "version"}, {!d->schema, "schema"}, {!d->create, "create"}};
    for (const auto& [absent, field] : fields)
      if (absent) missing += std::string(missing.empty() ? "" : ", ") + field;
    return "the plugin's descriptor is incomplete: no " + missing +
           " (name, version, schema and create are required)";
  }
  // An int read as the enum and back: any value is defined (PluginKind's underlying type).
  const int kind = static_cast<int>(d->kind);
  if (kind < static_cast<int>(PluginKind::kSource) || kind > static_cast<int>(PluginKind::kEstimator))
    return "the plugin's descriptor has kind " + std::to_string(kind) +
           ", expected 0-3 (source, sensor, codec or estimator)";
  std::string p = name_problem(d->name);
  if (p.empty()) p = version_problem(d->version);
  if (p.empty() && d->summary) p = summary_problem(d->summary);
  return p;
}

}  // namespace wisp
