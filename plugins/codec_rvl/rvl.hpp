#pragma once
// RVL (Wilson, "Fast Lossless Depth Image Compression", 2017), exactly as published: raster
// order; alternating runs of zeros and non-zeros; each run length and each non-zero pixel's
// zigzag-mapped delta from the previous non-zero pixel as variable-length nibbles (3 value
// bits, top bit = more follows, least significant group first); 8 nibbles to a 32-bit word,
// most significant nibble first; words little-endian on the wire; the last word padded with
// zero nibbles at the low end. The bytes are those of ROS compressed_depth_image_transport.
//
// `invalid` is the value the sensor uses for "no depth" (0 for RVL's native convention). It is
// swapped with 0 before coding and back after, so a frame marking missing depth as 65535 gets
// RVL's zero runs and the round trip stays bit-exact even when the frame also holds zeros.
// Both functions are reentrant and keep no state.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace wisp::rvl {

/// Appends the RVL stream of `count` pixels to `out` (resized to fit exactly).
void encode(const uint16_t* pixels, size_t count, uint16_t invalid, std::vector<uint8_t>& out);

/// Decodes exactly `count` pixels from `size` bytes at `in`. A stream that is corrupt (a run
/// longer than the pixels left, a nibble chain too long for its value, a zero-length run pair)
/// or truncated is a DataError naming the byte offset, counted from `base_offset` (the position
/// of `in` within the whole message). Never reads or writes out of bounds. Returns the number
/// of bytes of `in` the stream used (whole words).
size_t decode(const uint8_t* in, size_t size, size_t base_offset, uint16_t* pixels, size_t count,
              uint16_t invalid);

}  // namespace wisp::rvl
