// libFuzzer: codec_zstd's stream (header checks, zstd frame, predictor planes).
#include <zstd.h>

#include <cstddef>
#include <cstdint>

#include "wisp/error.hpp"
#include "zstd_stream.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  static ZSTD_DCtx* ctx = ZSTD_createDCtx();  // the fuzzer's process, not wisp's: reuse is fine
  try {
    const wisp::Image img = wisp::zstd_stream::decode(data, size, 0, 0, ctx);
    if (img.data->size() != img.raw_size()) __builtin_trap();
  } catch (const wisp::DataError&) {
  }
  return 0;
}
