#pragma once
// What the loader checks of a plugin's descriptor before it trusts anything in it, as a pure
// function of the descriptor's fields (no library, no calls through its pointers), so that a
// fuzzer can drive it with descriptors made of arbitrary bytes (tests/fuzz/).
#include <cstddef>
#include <string>

#include "wisp/plugin.hpp"

namespace wisp {

/// Longest name and version a descriptor may declare, and longest summary (bytes). A string
/// is read at most one byte past its limit, so one without its terminating NUL is refused
/// instead of read into whatever follows it.
inline constexpr size_t kMaxPluginNameBytes = 64;
inline constexpr size_t kMaxPluginVersionBytes = 64;
inline constexpr size_t kMaxPluginSummaryBytes = 512;

/// "" when `d` is a descriptor this wisp can use, else what is wrong with it, e.g. "plugin
/// built against wisp API version 4, ...". Checked, in this order: a descriptor at all, the API
/// version (first: the rest of the layout is only known for this version), Eigen's alignment,
/// name, version, schema and create present, the kind, then the strings: the name 1-64 of
/// [A-Za-z0-9_-] starting with a letter (it becomes a file name and a YAML value), the version
/// 1-64 printable ASCII characters, the summary (optional) at most 512 bytes of UTF-8 without
/// control characters (it is printed to terminals and into JSON). schema and create are only
/// checked to be non-null: nothing here calls them.
std::string descriptor_problem(const PluginDescriptor* d);

}  // namespace wisp
