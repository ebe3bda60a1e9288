// libFuzzer: the loader's check of a plugin's descriptor (descriptor_problem), on descriptors
// made of fuzz bytes, as a hostile library would export them. Input:
//   byte 0   which pointers are null: bit 0 name, 1 version, 2 summary, 3 schema, 4 create
//   byte 1   bits 0-2: name, version, summary given without their terminating NUL;
//            bit 3: api_version from the input instead of WISP_API_VERSION; bit 4: the same for
//            eigen_max_align_bytes
//   then     kind (4 bytes, any int), api_version and eigen_max_align_bytes (4 bytes each, when
//            bits 3 and 4 say so), then name, version and summary split at NUL bytes.
// Each string is a heap buffer of its own, so ASan reports any read past it; one "without its
// NUL" is padded to one byte over its limit (what the check may read) and no further.
// Oracles: schema and create trap if called; every message, and every string of a descriptor
// the check accepts, must be what `wisp plugins --json` can write (nlohmann::json refuses
// ill-formed UTF-8), and an accepted name must be a plain file name part.
#include <algorithm>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "plugin_descriptor_check.hpp"

namespace {

wisp::Schema trap_schema() { __builtin_trap(); }
std::unique_ptr<wisp::Plugin> trap_create(const wisp::Config&) { __builtin_trap(); }

struct Reader {
  const uint8_t* p;
  size_t n;
  uint8_t byte() {
    if (n == 0) return 0;
    --n;
    return *p++;
  }
  int32_t int32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= uint32_t{byte()} << (8 * i);
    int32_t out;
    std::memcpy(&out, &v, sizeof out);
    return out;
  }
};

// The bytes of `text` as a buffer of exactly the size the descriptor may have: with its NUL,
// or without one and padded to limit + 1 bytes.
std::unique_ptr<char[]> buffer(const std::string& text, bool terminated, size_t limit,
                               size_t& size) {
  size = terminated ? text.size() + 1 : std::max(text.size(), limit + 1);
  auto b = std::make_unique<char[]>(size);
  std::memset(b.get(), 'x', size);
  std::memcpy(b.get(), text.data(), text.size());
  if (terminated) b[text.size()] = '\0';
  return b;
}

void must_be_json_text(const std::string& s) {
  try {
    (void)nlohmann::json(s).dump();
  } catch (const nlohmann::json::exception&) {
    __builtin_trap();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  Reader in{data, size};
  const uint8_t nulls = in.byte(), flags = in.byte();
  wisp::PluginDescriptor d{};
  d.kind = static_cast<wisp::PluginKind>(in.int32());
  d.api_version = (flags & 8) ? in.int32() : WISP_API_VERSION;
  d.eigen_max_align_bytes = (flags & 16) ? in.int32() : EIGEN_MAX_ALIGN_BYTES;
  std::string parts[3];
  for (int k = 0; in.n > 0;) {
    const char c = static_cast<char>(in.byte());
    if (c == '\0' && k < 2) ++k;
    else if (c != '\0') parts[k].push_back(c);
  }
  const size_t limits[3] = {wisp::kMaxPluginNameBytes, wisp::kMaxPluginVersionBytes,
                            wisp::kMaxPluginSummaryBytes};
  std::unique_ptr<char[]> strings[3];
  size_t sizes[3];
  for (int k = 0; k < 3; ++k)
    strings[k] = buffer(parts[k], !(flags & (1 << k)), limits[k], sizes[k]);
  d.name = (nulls & 1) ? nullptr : strings[0].get();
  d.version = (nulls & 2) ? nullptr : strings[1].get();
  d.summary = (nulls & 4) ? nullptr : strings[2].get();
  d.schema = (nulls & 8) ? nullptr : &trap_schema;
  d.create = (nulls & 16) ? nullptr : &trap_create;

  const std::string problem = wisp::descriptor_problem(&d);
  must_be_json_text(problem);  // `wisp plugins --json` lists it under "errors"
  if (problem.empty()) {
    // Accepted: every string is terminated within its buffer, printable and JSON-safe.
    const char* fields[3] = {d.name, d.version, d.summary};
    for (int k = 0; k < 3; ++k) {
      if (!fields[k]) continue;
      const size_t n = ::strnlen(fields[k], sizes[k]);
      if (n == sizes[k] || n > limits[k]) __builtin_trap();
      must_be_json_text(std::string(fields[k], n));
      for (size_t i = 0; i < n; ++i)
        if (static_cast<unsigned char>(fields[k][i]) < 0x20 || fields[k][i] == 0x7f) __builtin_trap();
    }
    if (!d.name || !d.version || !d.schema || !d.create) __builtin_trap();
    if (std::strchr(d.name, '/') || std::strchr(d.name, '.') || d.name[0] == '\0') __builtin_trap();
  }
  return 0;
}
