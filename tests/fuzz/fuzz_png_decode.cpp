// libFuzzer: codec_png's PNG reader (libpng behind a setjmp boundary). The first byte picks
// RGB or BGR output.
#include <cstddef>
#include <cstdint>

#include "png_io.hpp"
#include "wisp/error.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 1) return 0;
  try {
    const wisp::Image img = wisp::png::decode(data + 1, size - 1, data[0] & 1, 0.001);
    if (img.data->size() != img.raw_size()) __builtin_trap();
  } catch (const wisp::DataError&) {
  }
  return 0;
}
