#pragma once
// Codec plugins encode and decode images (depth losslessly, colour lossless or lossy).
#include <cstdint>
#include <string>
#include <vector>

#include "wisp/image.hpp"
#include "wisp/plugin.hpp"

namespace wisp {

class Codec : public Plugin {
 public:
  PluginKind kind() const final { return PluginKind::kCodec; }
  /// The value of Image::encoding this codec produces and decodes, e.g. "rvl".
  virtual std::string encoding() const = 0;
  /// Encodes raw pixels; the result has `encoding` set and the original width, height, format.
  virtual Image encode(const Image& raw) const = 0;
  /// Decodes an encoded image. A corrupt or truncated stream is a DataError naming the byte
  /// offset; never an out-of-bounds read or write.
  virtual Image decode(const Image& encoded) const = 0;
};

}  // namespace wisp
