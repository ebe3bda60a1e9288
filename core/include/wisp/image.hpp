#pragma once
// A minimal image type, so the public API does not force OpenCV on every plugin. Pixel data is
// shared (copying an Image is cheap); an Image with a non-empty `encoding` holds compressed
// bytes that the runtime hands to the codec plugin registered for that encoding.
#include <atomic>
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
  /// Shared read-only; always made as a non-const vector (make_shared<std::vector<uint8_t>>)
  /// so that its only owner may write into it again (reusable_bytes).
  std::shared_ptr<const std::vector<uint8_t>> data;

  bool empty() const { return !data || data->empty(); }
  bool encoded() const { return !encoding.empty(); }
  size_t raw_size() const {
    return static_cast<size_t>(width) * height * bytes_per_pixel(format);
  }
};

/// A buffer of `size` bytes to write `img`'s new pixels into: the one `img.data` holds when
/// `img` is its only owner and its capacity suffices (no allocation: a frame pool's slot
/// decoded again), else a new one that `img.data` then holds. Anything sharing the old
/// buffer (a sample still held by a sensor) keeps it unchanged.
inline std::vector<uint8_t>& reusable_bytes(Image& img, size_t size) {
  if (img.data && img.data.use_count() == 1 && img.data->capacity() >= size) {
    // use_count() is a relaxed load: order our writes after the last other owner's reads,
    // which it finished before its release-decrement of the count.
    std::atomic_thread_fence(std::memory_order_acquire);
    auto& bytes = const_cast<std::vector<uint8_t>&>(*img.data);  // non-const object, see `data`
    bytes.resize(size);
    return bytes;
  }
  auto fresh = std::make_shared<std::vector<uint8_t>>(size);
  std::vector<uint8_t>& bytes = *fresh;
  img.data = std::move(fresh);
  return bytes;
}

}  // namespace wisp
