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

/// Encodes raw pixels (any PixelFormat) with `ctx` into `out` (resized; capacity reused).
void encode(const Image& raw, const Params& params, ZSTD_CCtx* ctx, std::vector<uint8_t>& out);

/// Decodes a stream into `out` (its pixels through reusable_bytes). `width`/`height` are what
/// the caller expects (0: take the header's).
void decode(const uint8_t* data, size_t size, int width, int height, ZSTD_DCtx* ctx, Image& out);

/// The same, into new storage (the fuzz targets and seed corpus use these).
inline std::vector<uint8_t> encode(const Image& raw, const Params& params, ZSTD_CCtx* ctx) {
  std::vector<uint8_t> out;
  encode(raw, params, ctx, out);
  return out;
}
inline Image decode(const uint8_t* data, size_t size, int width, int height, ZSTD_DCtx* ctx) {
  Image out;
  decode(data, size, width, height, ctx, out);
  return out;
}

}  // namespace wisp::zstd_stream
