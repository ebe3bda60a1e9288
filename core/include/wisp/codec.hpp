#pragma once
// Codec plugins encode and decode images (depth losslessly, colour lossless or lossy).
//
// The work is done by encode_into() and decode_into(), which write into storage the caller
// keeps from frame to frame: a live link at 30 fps that allocates a fresh 0.6 MB image a frame
// pays for faulting its pages in, which on a VM costs more than the decoding itself.
// encode() and decode() wrap them for callers that want a new Image each time.
#include <cstdint>
#include <memory>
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

  /// Encodes raw pixels into `out`, which is resized to the stream's length; its capacity is
  /// reused, so a vector kept across frames allocates only while it grows.
  virtual void encode_into(const Image& raw, std::vector<uint8_t>& out) const = 0;
  /// Decodes an encoded image into `out`: sets its width, height, format and depth unit,
  /// clears its encoding and writes the pixels through reusable_bytes() (the buffer `out`
  /// already holds when nobody else shares it, else a new one). `encoded` and `out` must be
  /// different objects. A corrupt or truncated stream is a DataError naming the byte offset;
  /// never an out-of-bounds read or write (`out`'s pixels are then unspecified).
  virtual void decode_into(const Image& encoded, Image& out) const = 0;

  /// Encodes into `out`'s byte buffer (reused when `out` is its only owner, see
  /// reusable_bytes) and gives `out` `raw`'s width, height, format and depth unit and this
  /// codec's `encoding`.
  void encode_image_into(const Image& raw, Image& out) const {
    encode_into(raw, reusable_bytes(out, 0));
    out.width = raw.width;
    out.height = raw.height;
    out.format = raw.format;
    out.depth_unit_m = raw.depth_unit_m;
    out.encoding = encoding();
  }

  /// A new encoded image: `raw`'s width, height, format and depth unit, `encoding` set.
  Image encode(const Image& raw) const {
    auto bytes = std::make_shared<std::vector<uint8_t>>();
    encode_into(raw, *bytes);
    Image out = raw;
    out.encoding = encoding();
    out.data = std::move(bytes);
    return out;
  }
  /// A new decoded image (in a buffer of its own).
  Image decode(const Image& encoded) const {
    Image out;
    decode_into(encoded, out);
    return out;
  }
};

}  // namespace wisp
