#pragma once
// JPEG through libjpeg(-turbo), for 8-bit colour and grey only: it is lossy, so depth never
// goes through it. Errors become DataErrors naming the byte offset the decoder had reached.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "wisp/image.hpp"

namespace wisp::jpeg {

/// Encodes kGray8, kRgb8 or kBgr8 pixels at `quality` (1-100).
std::vector<uint8_t> encode(const Image& raw, int quality);

/// Decodes a JPEG file to kGray8 or kRgb8 (kBgr8 when `want_bgr`).
Image decode(const uint8_t* data, size_t size, bool want_bgr);

}  // namespace wisp::jpeg
