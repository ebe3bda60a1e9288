#pragma once
// Reading colour and depth image files into wisp::Image with OpenCV, every failure a DataError
// that names the file (missing, unreadable, wrong size or pixel type). Header-only, so core does
// not depend on OpenCV: include it only from a plugin that links OpenCV (the RGB-D readers).
#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "wisp/error.hpp"
#include "wisp/image.hpp"
#include "wisp/limits.hpp"

namespace wisp::opencv {

namespace detail {

inline cv::Mat load(const std::string& path, int flags) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw DataError(path + ": image file not found");
  // imread reads whatever it is given: a FIFO would block it, a huge file fill memory.
  const std::string problem = input_file_problem(path, kMaxImageFileBytes);
  if (!problem.empty()) throw DataError(path + ": " + problem + " (an image file)");
  cv::Mat m;
  try {
    m = cv::imread(path, flags);
  } catch (const cv::Exception& e) {  // e.g. more pixels declared than kMaxImagePixels
    throw DataError(path + ": unreadable image (" + e.what() + "; at most " +
                    std::to_string(kMaxImagePixels) + " pixels)");
  }
  if (m.empty()) throw DataError(path + ": unreadable image (not a format OpenCV decodes)");
  return m;
}

inline Image wrap(const cv::Mat& m, PixelFormat f) {
  Image img;
  img.width = m.cols;
  img.height = m.rows;
  img.format = f;
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  img.data = std::make_shared<std::vector<uint8_t>>(c.datastart, c.dataend);
  return img;
}

}  // namespace detail

/// An 8-bit colour image file as kBgr8 (or kRgb8 when `rgb`).
inline Image read_color(const std::string& path, bool rgb) {
  cv::Mat m = detail::load(path, cv::IMREAD_COLOR);
  if (m.type() != CV_8UC3)
    throw DataError(path + ": expected an 8-bit colour image, found OpenCV type " +
                     std::to_string(m.type()));
  if (rgb) cv::cvtColor(m, m, cv::COLOR_BGR2RGB);
  return detail::wrap(m, rgb ? PixelFormat::kRgb8 : PixelFormat::kBgr8);
}

/// A 16-bit single-channel depth image file as kDepth16 with `unit_m` metres per unit; when
/// width/height are positive the image must have that size (the colour image's).
inline Image read_depth(const std::string& path, double unit_m, int width, int height) {
  const cv::Mat m = detail::load(path, cv::IMREAD_UNCHANGED);
  if (m.type() != CV_16UC1)
    throw DataError(path + ": expected a 16-bit single-channel depth image, found " +
                     std::to_string(m.channels()) + " channel(s) of " +
                     (m.depth() == CV_8U ? "8" : m.depth() == CV_16U ? "16" : "other") +
                     "-bit values");
  if (width > 0 && height > 0 && (m.cols != width || m.rows != height))
    throw DataError(path + ": expected a " + std::to_string(width) + "x" + std::to_string(height) +
                     " depth image (the colour image's size), found " + std::to_string(m.cols) +
                     "x" + std::to_string(m.rows));
  Image img = detail::wrap(m, PixelFormat::kDepth16);
  img.depth_unit_m = unit_m;
  return img;
}

}  // namespace wisp::opencv
