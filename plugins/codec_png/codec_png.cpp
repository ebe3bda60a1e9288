// codec_png: PNG (lossless; 16-bit depth, 8-bit grey and colour) or JPEG (lossy; colour only).
#include <zlib.h>

#include <atomic>
#include <memory>

#include "jpeg_io.hpp"
#include "png_io.hpp"
#include "wisp/codec.hpp"
#include "wisp/error.hpp"

namespace wisp {

class PngCodec : public Codec {
 public:
  static Schema schema() {
    Schema s;
    s.add("format", ValueType::kEnum, "png", "",
          "`png` (lossless, depth and colour; Image::encoding \"png\") or `jpeg` (lossy, colour "
          "and grey only; encoding \"jpeg\"). Encoding depth with `jpeg` is a config error.")
        .one_of({"png", "jpeg"});
    s.add("level", ValueType::kInt, "1", "",
          "PNG zlib compression level: 0 stores, 1 is fastest, 9 smallest and slowest.")
        .range(0, 9);
    s.add("strategy", ValueType::kEnum, "default", "",
          "PNG zlib strategy: `rle` is OpenCV's default and faster on depth; `filtered` and "
          "`huffman` are zlib's others.")
        .one_of({"default", "rle", "filtered", "huffman"});
    s.add("quality", ValueType::kInt, "90", "",
          "JPEG quality (1 worst, 100 best); ignored by png.")
        .range(1, 100);
    s.add("invalid_value", ValueType::kInt, "0", "depth units",
          "Depth value meaning \"no depth\" (usually 0; some exports use 65535), swapped with 0 "
          "before coding and "
          "back after (bit-exact). A non-zero value is written to the PNG's tEXt chunk "
          "`wisp-invalid-value`, so decoding needs no configuration; other PNG readers see "
          "the swapped values. png only.")
        .range(0, 65535);
    return s;
  }

  explicit PngCodec(const Config& c)
      : config_(c),
        jpeg_(c.get_string("format") == "jpeg"),
        quality_(static_cast<int>(c.get_int("quality"))) {
    options_.level = static_cast<int>(c.get_int("level"));
    const std::string strategy = c.get_string("strategy");
    options_.strategy = strategy == "rle"        ? Z_RLE
                        : strategy == "filtered" ? Z_FILTERED
                        : strategy == "huffman"  ? Z_HUFFMAN_ONLY
                                                 : Z_DEFAULT_STRATEGY;
    options_.invalid = static_cast<uint16_t>(c.get_int("invalid_value"));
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
