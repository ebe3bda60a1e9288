#pragma once
// A minimal image type, so the public API does not force OpenCV on every plugin. Pixel data is
// shared (copying an Image is cheap); an Image with a non-empty `encoding` holds compressed
// bytes that the runtime hands to the codec plugin registered for that encoding.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

namespace wisp {

enum class PixelFormat : int {
  kGray8 = 0,   ///< 1 byte a pixel
  kRgb8 = 1,    ///< 3 bytes a pixel, R G B
  kBgr8 = 2,    ///< 3 bytes a pixel, B G R (OpenCV's order)
  kDepth16 = 3, ///< uint16 a pixel, host byte order, in units of `depth_unit_m`
};

/// Bytes per pixel of a format.
inline int bytes_per_pixel(PixelFormat f) {
  switch (f) {
    case PixelFormat::kGray8: return 1;
    case PixelFormat::kRgb8:
    case PixelFormat::kBgr8: return 3;
    case PixelFormat::kDepth16: return 2;
  }
  return 0;
}

struct Image {
  int width = 0;
  int height = 0;
  PixelFormat format = PixelFormat::kGray8;
  /// Metres per depth unit for kDepth16 (0.001 for millimetres, 0.0002 for TUM's 5000 factor).
  double depth_unit_m = 0.001;
  /// Empty for raw pixels; otherwise the name of the codec that can decode `data` (e.g. "rvl").
  std::string encoding;
  /// Raw pixels, row-major, no padding (width * height * bytes_per_pixel), or encoded bytes.
  std::shared_ptr<const std::vector<uint8_t>> data;

  bool empty() const { return !data || data->empty(); }
  bool encoded() const { return !encoding.empty(); }
  size_t raw_size() const {
    return static_cast<size_t>(width) * height * bytes_per_pixel(format);
  }
};

}  // namespace wisp
