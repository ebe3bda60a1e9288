#pragma once
// Every key of the codec_zstd codec, declared once (wisp/option_binding.hpp).
#include <string>

#include "wisp/config.hpp"
#include "zstd_stream.hpp"

namespace wisp::zstd_stream {

struct ZstdCodecOptions {
  Params params;  ///< its level is the stream's own default
  std::string predictor = "up";  ///< into params.predictor
  int invalid_value = 0;         ///< into params.invalid
};

Schema zstd_codec_schema();
/// Reads a validated config section.
ZstdCodecOptions read_zstd_codec_options(const Config& config);

}  // namespace wisp::zstd_stream
