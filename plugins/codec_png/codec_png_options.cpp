#include "codec_png_options.hpp"

#include <zlib.h>

#include "wisp/option_binding.hpp"

namespace wisp::png {
namespace {

using O = PngCodecOptions;

const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .choice("format", {"png", "jpeg"},
              "`png` (lossless, depth and colour; Image::encoding \"png\") or `jpeg` (lossy, "
              "colour and grey only; encoding \"jpeg\"). Encoding depth with `jpeg` is a config "
              "error.",
              [](O& o) -> std::string& { return o.format; })
      .integer("level", "", 0, 9,
               "PNG zlib compression level: 0 stores, 1 is fastest, 9 smallest and slowest.",
               [](O& o) -> int& { return o.png.level; })
      .choice("strategy", {"default", "rle", "filtered", "huffman"},
              "PNG zlib strategy: `rle` is OpenCV's default and faster on depth; `filtered` and "
              "`huffman` are zlib's others.",
              [](O& o) -> std::string& { return o.strategy; })
      .integer("quality", "", 1, 100, "JPEG quality (1 worst, 100 best); ignored by png.",
               [](O& o) -> int& { return o.quality; })
      .integer("invalid_value", "depth units", 0, 65535,
               "Depth value meaning \"no depth\" (usually 0; some exports use 65535), swapped "
               "with 0 before coding and back after (bit-exact). A non-zero value is written to "
               "the PNG's tEXt chunk `wisp-invalid-value`, so decoding needs no configuration; "
               "other PNG readers see the swapped values. png only.",
               [](O& o) -> int& { return o.invalid_value; });
  return b;
}

}  // namespace

Schema png_codec_schema() { return binding().schema(); }

PngCodecOptions read_png_codec_options(const Config& c) {
  PngCodecOptions o = binding().read(c);
  o.png.strategy = o.strategy == "rle"        ? Z_RLE
                   : o.strategy == "filtered" ? Z_FILTERED
                   : o.strategy == "huffman"  ? Z_HUFFMAN_ONLY
                                              : Z_DEFAULT_STRATEGY;
  o.png.invalid = static_cast<uint16_t>(o.invalid_value);
  return o;
}

}  // namespace wisp::png
