// libFuzzer: codec_png's JPEG reader (libjpeg behind a setjmp boundary).
#include <cstddef>
#include <cstdint>

#include "jpeg_io.hpp"
#include "wisp/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  try {
    const wisp::Image img = wisp::jpeg::decode(data + 1, size - 1, data[0] & 1);
    if (img.data->size() != img.raw_size()) __builtin_trap();
  } catch (const wisp::DataError&) {
  }
  return 0;
}
