// codec_png: PNG (lossless; 16-bit depth, 8-bit grey and colour) or JPEG (lossy; colour only).
#include <atomic>
#include <memory>

#include "codec_png_options.hpp"
#include "jpeg_io.hpp"
#include "png_io.hpp"
#include "wisp/codec.hpp"
#include "wisp/error.hpp"

namespace wisp {

class PngCodec : public Codec {
 public:
  static Schema schema() { return png::png_codec_schema(); }

  explicit PngCodec(const Config& c) : PngCodec(c, png::read_png_codec_options(c)) {}

  PngCodec(const Config& c, const png::PngCodecOptions& o)
      : config_(c), jpeg_(o.format == "jpeg"), quality_(o.quality), options_(o.png) {
    if (jpeg_ && options_.invalid != 0)
      c.fail("invalid_value", "expected 0 with format: jpeg (jpeg is lossy and never codes "
                              "depth), found " + std::to_string(options_.invalid));
  }

  std::string encoding() const override { return jpeg_ ? "jpeg" : "png"; }

  void encode_into(const Image& raw, std::vector<uint8_t>& out) const override {
    if (jpeg_) {
      if (raw.format == PixelFormat::kDepth16)
        config_.fail("format", "expected png for 16-bit depth: jpeg is lossy and would break "
                               "the depth geometry");
      jpeg::encode(raw, quality_, out);
    } else {
      png::encode(raw, options_, out);
    }
    ++encoded_;
  }

  void decode_into(const Image& encoded, Image& out) const override {
    if (!encoded.data || encoded.data->empty())
      throw DataError(encoding() + " stream: empty, stream ends at byte offset 0");
    const bool bgr = encoded.format == PixelFormat::kBgr8;
    if (jpeg_)
      jpeg::decode(encoded.data->data(), encoded.data->size(), bgr, out);
    else
      png::decode(encoded.data->data(), encoded.data->size(), bgr, encoded.depth_unit_m, out);
    if ((encoded.width && encoded.width != out.width) ||
        (encoded.height && encoded.height != out.height))
      throw DataError(encoding() + " stream: header says " + std::to_string(out.width) + "x" +
                      std::to_string(out.height) + ", the image says " +
                      std::to_string(encoded.width) + "x" + std::to_string(encoded.height) +
                      " (byte offset 16)");
    out.depth_unit_m = encoded.depth_unit_m;
    ++decoded_;
  }

  Metrics metrics() const override {
    return {{"encoded_frames", static_cast<double>(encoded_)},
            {"decoded_frames", static_cast<double>(decoded_)}};
  }

 private:
  Config config_;  // kept to name `format` (with its file:line:col) in a late config error
  bool jpeg_;
  int quality_;
  png::WriteOptions options_;
  mutable std::atomic<uint64_t> encoded_{0};
  mutable std::atomic<uint64_t> decoded_{0};
};

}  // namespace wisp

WISP_PLUGIN(wisp::PngCodec, wisp::PluginKind::kCodec, "codec_png", "1.0.0",
            "PNG (lossless, levels 0-9) for depth and colour; JPEG (lossy) for colour")
