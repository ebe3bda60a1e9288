// libFuzzer: the RVL framing parsers (wisp "WRVL" header with CRC, and ROS compressedDepth's
// 20-byte header) followed by the decoder, as codec_rvl's decode() runs them.
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

#include "framing.hpp"
#include "rvl.hpp"
#include "wisp/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    const wisp::rvl::Header h = wisp::rvl::parse(data, size);
    const size_t count = static_cast<size_t>(h.width) * h.height;
    if (count > (size_t{1} << 20)) return 0;  // valid but too big to be worth the fuzzer's time
    std::vector<uint16_t> pixels(count);
    if (h.stored)
      std::memcpy(pixels.data(), data + h.payload_offset, 2 * count);
    else
      wisp::rvl::decode(data + h.payload_offset, h.payload_size, h.payload_offset, pixels.data(),
                        count, h.swap());
  } catch (const wisp::DataError&) {
  }
  return 0;
}
