#pragma once
// Reading colour and depth image files into wisp::Image, with every failure a DataError that
// names the file (missing, unreadable, wrong size or pixel type).
#include <string>

#include "wisp/image.hpp"

namespace wisp::tum {

/// An 8-bit colour (or grey) image file as kBgr8 (or kRgb8 when `rgb`).
Image read_color(const std::string& path, bool rgb);
/// A 16-bit single-channel depth image file as kDepth16 with the given metres per unit.
/// When width/height are positive the image must have that size.
Image read_depth(const std::string& path, double unit_m, int width, int height);

}  // namespace wisp::tum
