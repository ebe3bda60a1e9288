#pragma once
// Every key of the codec_png codec, declared once (wisp/option_binding.hpp).
#include <string>

#include "png_io.hpp"
#include "wisp/config.hpp"

namespace wisp::png {

struct PngCodecOptions {
  std::string format = "png";  ///< png (lossless) or jpeg (lossy, colour only)
  /// PNG's zlib level (its own default), strategy and the depth value meaning "no depth".
  WriteOptions png;
  std::string strategy = "default";  ///< into png.strategy
  int invalid_value = 0;             ///< into png.invalid
  int quality = 90;                  ///< JPEG's
};

Schema png_codec_schema();
/// Reads a validated config section.
PngCodecOptions read_png_codec_options(const Config& config);

}  // namespace wisp::png
