// libFuzzer: the bare RVL decoder. The first two bytes choose the frame size (1-64 x 1-64) and
// the third the invalid value (0 or 65535), the rest is the stream. Any input must decode or
// throw DataError; ASan/UBSan catch everything else.
#include <cstddef>
#include <cstdint>
#include <vector>

#include "rvl.hpp"
#include "wisp/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 3) return 0;
  const size_t w = 1 + data[0] % 64, h = 1 + data[1] % 64;
  const uint16_t invalid = data[2] & 1 ? 65535 : 0;
  std::vector<uint16_t> pixels(w * h);
  try {
    wisp::rvl::decode(data + 3, size - 3, 3, pixels.data(), pixels.size(), invalid);
    // A stream that decodes must be what the encoder makes of its pixels.
    std::vector<uint8_t> again;
    wisp::rvl::encode(pixels.data(), pixels.size(), invalid, again);
    std::vector<uint16_t> twice(pixels.size());
    wisp::rvl::decode(again.data(), again.size(), 0, twice.data(), twice.size(), invalid);
    if (twice != pixels) __builtin_trap();
  } catch (const wisp::DataError&) {
  }
  return 0;
}
