#include "codec_zstd_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::zstd_stream {
namespace {

using O = ZstdCodecOptions;

const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .integer("level", "", -7, 19,
               "zstd level: negative levels are faster and larger, 1 is the speed/ratio sweet "
               "spot on depth, up to 19 is smaller and much slower.",
               [](O& o) -> int& { return o.params.level; })
      .choice("predictor", {"left", "up", "none"},
              "Residual each sample is coded as: `up` (minus the one above; decodes fastest, "
              "the undo is one vector add a row), `left` (minus the left neighbour, a row's "
              "first sample minus the one above; ~2% smaller on depth, slower to decode) or "
              "`none` (raw samples, still split into byte planes).",
              [](O& o) -> std::string& { return o.predictor; })
      .integer("invalid_value", "depth units", 0, 65535,
               "Depth value meaning \"no depth\" (usually 0; some exports use 65535), swapped "
               "with 0 before coding and back after (bit-exact; stored in the header). Depth "
               "only.",
               [](O& o) -> int& { return o.invalid_value; });
  return b;
}

}  // namespace

Schema zstd_codec_schema() { return binding().schema(); }

ZstdCodecOptions read_zstd_codec_options(const Config& c) {
  ZstdCodecOptions o = binding().read(c);
  o.params.invalid = static_cast<uint16_t>(o.invalid_value);
  o.params.predictor = o.predictor == "left" ? planes::Predictor::kLeft
                       : o.predictor == "up" ? planes::Predictor::kUp
                                             : planes::Predictor::kNone;
  return o;
}

}  // namespace wisp::zstd_stream
