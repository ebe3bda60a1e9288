#pragma once
// JPEG through libjpeg(-turbo), for 8-bit colour and grey only: it is lossy, so depth never
// goes through it. Errors become DataErrors naming the byte offset the decoder had reached.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "wisp/image.hpp"

namespace wisp::jpeg {

/// Encodes kGray8, kRgb8 or kBgr8 pixels at `quality` (1-100) into `out` (resized; its
/// capacity reused).
void encode(const Image& raw, int quality, std::vector<uint8_t>& out);

/// Decodes a JPEG file to kGray8 or kRgb8 (kBgr8 when `want_bgr`) into `out`, its pixels
/// through reusable_bytes().
void decode(const uint8_t* data, size_t size, bool want_bgr, Image& out);

/// The same, into new storage (the fuzz targets and seed corpus use these).
inline std::vector<uint8_t> encode(const Image& raw, int quality) {
  std::vector<uint8_t> out;
  encode(raw, quality, out);
  return out;
}
inline Image decode(const uint8_t* data, size_t size, bool want_bgr) {
  Image out;
  decode(data, size, want_bgr, out);
  return out;
}

}  // namespace wisp::jpeg
