// libFuzzer: the bare RVL decoder, both kernels. The first two bytes choose the frame size
// (1-64 x 1-64) and the third the swapped value (0 or 65535), the rest is the stream. Any input
// must decode or throw DataError (ASan/UBSan catch everything else), and the scalar and SSE4.1
// kernels must agree: the same pixels or the same error message; and on what decodes, the same
// encoder bytes and swap choice.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rvl.hpp"
#include "wisp/error.hpp"

namespace {

using wisp::rvl::Kernel;

/// Decodes with kernel `k`: the error message, or "" and the pixels.
std::string decode_with(Kernel k, const uint8_t* in, size_t size, uint16_t swap,
                        std::vector<uint16_t>& pixels) {
  try {
    wisp::rvl::decode(in, size, 3, pixels.data(), pixels.size(), swap, k);
    return "";
  } catch (const wisp::DataError& e) {
    return e.what();
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  if (size < 3) return 0;
  const size_t w = 1 + data[0] % 64, h = 1 + data[1] % 64;
  const uint16_t swap = data[2] & 1 ? 65535 : 0;
  const bool simd = wisp::rvl::resolve(Kernel::kSse41) == Kernel::kSse41;
  std::vector<uint16_t> pixels(w * h), other(w * h);
  const std::string err = decode_with(Kernel::kScalar, data + 3, size - 3, swap, pixels);
  if (simd) {
    const std::string err2 = decode_with(Kernel::kSse41, data + 3, size - 3, swap, other);
    if (err != err2) __builtin_trap();
    if (err.empty() && other != pixels) __builtin_trap();
  }
  if (!err.empty()) return 0;
  // A stream that decodes must be what the encoder makes of its pixels.
  std::vector<uint8_t> again;
  wisp::rvl::encode(pixels.data(), pixels.size(), swap, again, Kernel::kScalar);
  if (simd) {
    std::vector<uint8_t> again2;
    wisp::rvl::encode(pixels.data(), pixels.size(), swap, again2, Kernel::kSse41);
    if (again2 != again) __builtin_trap();
    if (wisp::rvl::choose_swap(pixels.data(), pixels.size(), 65535, Kernel::kSse41) !=
        wisp::rvl::choose_swap(pixels.data(), pixels.size(), 65535, Kernel::kScalar))
      __builtin_trap();
  }
  std::vector<uint16_t> twice(pixels.size());
  if (!decode_with(Kernel::kScalar, again.data(), again.size(), swap, twice).empty() ||
      twice != pixels)
    __builtin_trap();
  return 0;
}
