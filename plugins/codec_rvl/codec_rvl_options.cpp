#include "codec_rvl_options.hpp"

#include "wisp/option_binding.hpp"

namespace wisp::rvl {
namespace {

using O = RvlCodecOptions;

const OptionBinding<O>& binding() {
  static const auto b = OptionBinding<O>()
      .choice("framing", {"wisp", "ros"},
              "Container encode() writes: `wisp` (header with size, depth unit and CRC-32) or "
              "`ros` (bit-compatible with ROS compressed_depth_image_transport, format \"16UC1; "
              "compressedDepth rvl\"). decode() reads both.",
              [](O& o) -> std::string& { return o.framing; })
      .integer("invalid_value", "depth units", 0, 65535,
               "The value the sensor writes for missing depth (0 for Kinect-style sensors; some "
               "exports use 65535). wisp framing only: in a frame holding more of it than zeros "
               "it is swapped with 0 before coding so RVL's zero runs apply (a header flag "
               "records whether it was), and swapped back after; the round trip stays "
               "bit-exact either way. Must be 0 with `framing: ros` (ROS has no swap: its "
               "publisher zeroes depth beyond depth_max instead).",
               [](O& o) -> int& { return o.invalid_value; })
      .choice("kernel", {"auto", "scalar", "sse4.1"},
              "The implementation that codes: `auto` takes SSE4.1 when the CPU has it (checked "
              "at run time), else the portable scalar code; `scalar` or `sse4.1` forces one (to "
              "test or measure). All give the same bytes and pixels.",
              [](O& o) -> std::string& { return o.kernel; });
  return b;
}

}  // namespace

Schema rvl_codec_schema() { return binding().schema(); }

RvlCodecOptions read_rvl_codec_options(const Config& c) { return binding().read(c); }

}  // namespace wisp::rvl
