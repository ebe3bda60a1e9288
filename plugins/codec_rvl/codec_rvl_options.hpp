#pragma once
// Every key of the codec_rvl codec, declared once (wisp/option_binding.hpp).
#include <string>

#include "wisp/config.hpp"

namespace wisp::rvl {

struct RvlCodecOptions {
  std::string framing = "wisp";  ///< wisp or ros
  int invalid_value = 0;         ///< the sensor's value for missing depth (wisp framing)
  std::string kernel = "auto";   ///< auto, scalar or sse4.1
};

Schema rvl_codec_schema();
/// Reads a validated config section.
RvlCodecOptions read_rvl_codec_options(const Config& config);

}  // namespace wisp::rvl
