#pragma once
// RVL (Wilson, "Fast Lossless Depth Image Compression", 2017), exactly as published: raster
// order; alternating runs of zeros and non-zeros; each run length and each non-zero pixel's
// zigzag-mapped delta from the previous non-zero pixel as variable-length nibbles (3 value
// bits, top bit = more follows, least significant group first); 8 nibbles to a 32-bit word,
// most significant nibble first; words little-endian on the wire; the last word padded with
// zero nibbles at the low end. The bytes are those of ROS compressed_depth_image_transport.
//
// `swap` is the value exchanged with 0 before coding and back after (0: none, plain RVL). A
// frame that marks missing depth with 65535 gets RVL's zero runs that way, and since the swap
// is a bijection the round trip stays bit-exact even when the frame also holds zeros.
// choose_swap() says whether the swap pays off for a frame; the framing records the choice.
//
// Two kernels give byte-identical streams and pixels (and the same errors): a portable scalar
// one and an SSE4.1 one (x86-64 CPUs that have SSE4.1 and POPCNT, picked at run time), so the
// plugin runs on any CPU. All functions are reentrant and keep no state.
#include <cstddef>
#include <cstdint>
#include <vector>

namespace wisp::rvl {

enum class Kernel {
  kAuto,    ///< the fastest this CPU supports
  kScalar,  ///< portable C++
  kSse41,   ///< SSE4.1 + POPCNT (falls back to kScalar on a CPU without them)
};
/// What kAuto (or a kernel this CPU lacks) runs as here.
Kernel resolve(Kernel k);
const char* kernel_name(Kernel k);

/// `invalid` if more pixels hold `invalid` than hold 0 (then swapping them gives longer zero
/// runs), else 0. Always 0 for invalid == 0.
uint16_t choose_swap(const uint16_t* pixels, size_t count, uint16_t invalid,
                     Kernel k = Kernel::kAuto);

/// Appends the RVL stream of `count` pixels to `out` (resized to fit exactly).
void encode(const uint16_t* pixels, size_t count, uint16_t swap, std::vector<uint8_t>& out,
            Kernel k = Kernel::kAuto);

/// Decodes exactly `count` pixels from `size` bytes at `in`. A stream that is corrupt (a run
/// longer than the pixels left, a nibble chain too long for its value, a zero-length run pair)
/// or truncated is a DataError naming the byte offset, counted from `base_offset` (the position
/// of `in` within the whole message). Never reads or writes out of bounds. Returns the number
/// of bytes of `in` the stream used (whole words).
size_t decode(const uint8_t* in, size_t size, size_t base_offset, uint16_t* pixels, size_t count,
              uint16_t swap, Kernel k = Kernel::kAuto);

}  // namespace wisp::rvl
