#pragma once
// PNG through libpng: 16-bit grey (depth), 8-bit grey and 8-bit RGB/BGR. libpng reports errors
// with longjmp, so each call keeps its C++ objects outside the setjmp frame and turns a libpng
// error into a DataError naming the byte offset the reader had reached.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "wisp/image.hpp"

namespace wisp::png {

struct WriteOptions {
  int level = 1;          ///< zlib level 0-9
  int strategy = 0;       ///< zlib strategy (Z_DEFAULT_STRATEGY, Z_RLE, ...)
  uint16_t invalid = 0;   ///< depth: swapped with 0 before coding, noted in a tEXt chunk
};

/// Encodes raw pixels (any PixelFormat) as a PNG file into `out` (resized; capacity reused).
void encode(const Image& raw, const WriteOptions& options, std::vector<uint8_t>& out);

/// Decodes a PNG file into `out` (pixels through reusable_bytes()). Grey 16-bit becomes
/// kDepth16 (host order), grey 8-bit kGray8, colour kRgb8 (kBgr8 when `want_bgr`); palettes
/// are expanded, alpha and 16-bit colour reduced. `depth_unit_m` is copied into the result.
void decode(const uint8_t* data, size_t size, bool want_bgr, double depth_unit_m, Image& out);

/// The same, into new storage (the fuzz targets and seed corpus use these).
inline std::vector<uint8_t> encode(const Image& raw, const WriteOptions& options) {
  std::vector<uint8_t> out;
  encode(raw, options, out);
  return out;
}
inline Image decode(const uint8_t* data, size_t size, bool want_bgr, double depth_unit_m) {
  Image out;
  decode(data, size, want_bgr, depth_unit_m, out);
  return out;
}

/// Keyword of the tEXt chunk holding a non-zero invalid_value.
inline constexpr char kInvalidKey[] = "wisp-invalid-value";

}  // namespace wisp::png
