#pragma once
// The reversible transform codec_zstd applies before zstd: a predictor turns each sample into
// its residual from a neighbour (zigzag-mapped, so small either way), and the residuals are
// split into byte planes (depth: all low bytes, then all high bytes; colour: one plane per
// channel), which zstd's entropy stage compresses far better than interleaved bytes.
#include <cstddef>
#include <cstdint>

namespace wisp::planes {

enum class Predictor : uint8_t { kNone = 0, kLeft = 1, kUp = 2 };

/// Depth: `invalid` swapped with 0 (bit-exact), residuals of 16-bit samples, low plane then
/// high plane into `out` (2 * width * height bytes).
void split_depth(const uint16_t* px, int width, int height, uint16_t invalid, Predictor p,
                 uint8_t* out);
void join_depth(const uint8_t* in, int width, int height, uint16_t invalid, Predictor p,
                uint16_t* px);

/// 8-bit samples with `channels` interleaved channels: one residual plane per channel.
void split_bytes(const uint8_t* px, int width, int height, int channels, Predictor p,
                 uint8_t* out);
void join_bytes(const uint8_t* in, int width, int height, int channels, Predictor p,
                uint8_t* px);

}  // namespace wisp::planes
