// Predictor + byte planes. The loops are written so the compiler vectorises the encoder (each
// residual depends only on the input) and the decoder is one running sum per row.
#include "planes.hpp"

#include <vector>

namespace wisp::planes {
namespace {

inline uint16_t swap_invalid(uint16_t v, uint16_t invalid) {
  const uint16_t hit = static_cast<uint16_t>(0u - static_cast<unsigned>((v == invalid) | (v == 0)));
  return static_cast<uint16_t>(v ^ (hit & invalid));
}
inline uint16_t zig16(uint16_t d) {
  return static_cast<uint16_t>((d << 1) ^ static_cast<uint16_t>(static_cast<int16_t>(d) >> 15));
}
inline uint16_t unzig16(uint16_t z) {
  return static_cast<uint16_t>((z >> 1) ^ static_cast<uint16_t>(0u - (z & 1u)));
}
inline uint8_t zig8(uint8_t d) {
  return static_cast<uint8_t>((d << 1) ^ static_cast<uint8_t>(static_cast<int8_t>(d) >> 7));
}
inline uint8_t unzig8(uint8_t z) {
  return static_cast<uint8_t>((z >> 1) ^ static_cast<uint8_t>(0u - (z & 1u)));
}

}  // namespace

void split_depth(const uint16_t* px, int width, int height, uint16_t invalid, Predictor p,
                 uint8_t* out) {
  const size_t n = static_cast<size_t>(width) * height;
  uint8_t* lo = out;
  uint8_t* hi = out + n;
  // Per thread and reused: no allocation a frame.
  thread_local std::vector<uint16_t> row, above;
  row.assign(width, 0);
  above.assign(width, 0);
  for (int y = 0; y < height; ++y) {
    const uint16_t* in = px + static_cast<size_t>(y) * width;
    for (int x = 0; x < width; ++x) row[x] = swap_invalid(in[x], invalid);
    const size_t o = static_cast<size_t>(y) * width;
    // left: the row's first sample predicts from the one above it; up: from the row above.
    if (p == Predictor::kLeft) {
      const uint16_t z = zig16(static_cast<uint16_t>(row[0] - above[0]));
      lo[o] = static_cast<uint8_t>(z);
      hi[o] = static_cast<uint8_t>(z >> 8);
      for (int x = 1; x < width; ++x) {
        const uint16_t r = zig16(static_cast<uint16_t>(row[x] - row[x - 1]));
        lo[o + x] = static_cast<uint8_t>(r);
        hi[o + x] = static_cast<uint8_t>(r >> 8);
      }
    } else {
      for (int x = 0; x < width; ++x) {
        const uint16_t r = p == Predictor::kUp ? zig16(static_cast<uint16_t>(row[x] - above[x]))
                                               : row[x];
        lo[o + x] = static_cast<uint8_t>(r);
        hi[o + x] = static_cast<uint8_t>(r >> 8);
      }
    }
    row.swap(above);
  }
}

void join_depth(const uint8_t* in, int width, int height, uint16_t invalid, Predictor p,
                uint16_t* px) {
  const size_t n = static_cast<size_t>(width) * height;
  const uint8_t* lo = in;
  const uint8_t* hi = in + n;
  thread_local std::vector<uint16_t> above;  // per thread and reused: no allocation a frame
  above.assign(width, 0);
  for (int y = 0; y < height; ++y) {
    const size_t o = static_cast<size_t>(y) * width;
    uint16_t* out = px + o;
    if (p == Predictor::kLeft) {
      uint16_t v = above[0];
      for (int x = 0; x < width; ++x) {
        v = static_cast<uint16_t>(v + unzig16(static_cast<uint16_t>(lo[o + x] | hi[o + x] << 8)));
        above[x] = v;
      }
    } else {
      for (int x = 0; x < width; ++x) {
        const uint16_t r = static_cast<uint16_t>(lo[o + x] | hi[o + x] << 8);
        above[x] = p == Predictor::kUp ? static_cast<uint16_t>(above[x] + unzig16(r)) : r;
      }
    }
    // `above` now holds this row in the coded domain; undo the swap into the output.
    for (int x = 0; x < width; ++x) out[x] = swap_invalid(above[x], invalid);
  }
}

void split_bytes(const uint8_t* px, int width, int height, int channels, Predictor p,
                 uint8_t* out) {
  const size_t n = static_cast<size_t>(width) * height;
  const size_t stride = static_cast<size_t>(width) * channels;
  for (int c = 0; c < channels; ++c) {
    uint8_t* plane = out + c * n;
    for (int y = 0; y < height; ++y) {
      const uint8_t* row = px + y * stride + c;
      const uint8_t* up = y ? row - stride : nullptr;
      uint8_t* o = plane + static_cast<size_t>(y) * width;
      for (int x = 0; x < width; ++x) {
        const uint8_t v = row[x * channels];
        const uint8_t pred = p == Predictor::kLeft ? (x ? row[(x - 1) * channels] : (up ? up[0] : 0))
                             : p == Predictor::kUp ? (up ? up[x * channels] : 0)
                                                   : 0;
        o[x] = p == Predictor::kNone ? v : zig8(static_cast<uint8_t>(v - pred));
      }
    }
  }
}

void join_bytes(const uint8_t* in, int width, int height, int channels, Predictor p,
                uint8_t* px) {
  const size_t n = static_cast<size_t>(width) * height;
  const size_t stride = static_cast<size_t>(width) * channels;
  for (int c = 0; c < channels; ++c) {
    const uint8_t* plane = in + c * n;
    for (int y = 0; y < height; ++y) {
      uint8_t* row = px + y * stride + c;
      const uint8_t* up = y ? row - stride : nullptr;
      const uint8_t* r = plane + static_cast<size_t>(y) * width;
      for (int x = 0; x < width; ++x) {
        const uint8_t pred = p == Predictor::kLeft ? (x ? row[(x - 1) * channels] : (up ? up[0] : 0))
                             : p == Predictor::kUp ? (up ? up[x * channels] : 0)
                                                   : 0;
        row[x * channels] = p == Predictor::kNone ? r[x] : static_cast<uint8_t>(pred + unzig8(r[x]));
      }
    }
  }
}

}  // namespace wisp::planes
