#pragma once
// The codec_zstd stream: a 32-byte header, then one zstd frame of the predictor residual planes.
//   0 "WZSD"  4 u8 version (1)  5 u8 PixelFormat  6 u8 predictor  7 u8 reserved (0)
//   8 u32 width  12 u32 height  16 u16 invalid_value  18 u16 reserved (0)  20 f64 depth_unit_m
//   28 u32 size of the zstd frame.
// zstd checks its own input; a frame whose content size is not the image's is rejected before
// anything is decoded. Errors are DataErrors naming the byte offset.
#include <zstd.h>

#include <cstddef>
#include <cstdint>
#include <vector>

#include "planes.hpp"
#include "wisp/image.hpp"

namespace wisp::zstd_stream {

struct Params {
  int level = 1;
  planes::Predictor predictor = planes::Predictor::kUp;
  uint16_t invalid = 0;  ///< depth only
};

/// Encodes raw pixels (any PixelFormat) with `ctx`.
std::vector<uint8_t> encode(const Image& raw, const Params& params, ZSTD_CCtx* ctx);

/// Decodes a stream. `width`/`height` are what the caller expects (0: take the header's).
Image decode(const uint8_t* data, size_t size, int width, int height, ZSTD_DCtx* ctx);

}  // namespace wisp::zstd_stream
