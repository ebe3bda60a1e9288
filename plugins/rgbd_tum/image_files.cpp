#include "image_files.hpp"

#include <filesystem>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "wisp/text_reader.hpp"

namespace wisp::tum {
namespace {

cv::Mat load(const std::string& path, int flags) {
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) throw_data_error(path + ": image file not found");
  cv::Mat m;
  try {
    m = cv::imread(path, flags);
  } catch (const cv::Exception& e) {
    throw_data_error(path + ": unreadable image (" + e.what() + ")");
  }
  if (m.empty()) throw_data_error(path + ": unreadable image (not a format OpenCV decodes)");
  return m;
}

Image wrap(const cv::Mat& m, PixelFormat f) {
  Image img;
  img.width = m.cols;
  img.height = m.rows;
  img.format = f;
  const cv::Mat c = m.isContinuous() ? m : m.clone();
  img.data = std::make_shared<const std::vector<uint8_t>>(c.datastart, c.dataend);
  return img;
}

}  // namespace

Image read_color(const std::string& path, bool rgb) {
  cv::Mat m = load(path, cv::IMREAD_COLOR);
  if (m.type() != CV_8UC3)
    throw_data_error(path + ": expected an 8-bit colour image, found OpenCV type " +
                     std::to_string(m.type()));
  if (rgb) cv::cvtColor(m, m, cv::COLOR_BGR2RGB);
  return wrap(m, rgb ? PixelFormat::kRgb8 : PixelFormat::kBgr8);
}

Image read_depth(const std::string& path, double unit_m, int width, int height) {
  const cv::Mat m = load(path, cv::IMREAD_UNCHANGED);
  if (m.type() != CV_16UC1)
    throw_data_error(path + ": expected a 16-bit single-channel depth image, found " +
                     std::to_string(m.channels()) + " channel(s) of " +
                     (m.depth() == CV_8U ? "8" : m.depth() == CV_16U ? "16" : "other") +
                     "-bit values");
  if (width > 0 && height > 0 && (m.cols != width || m.rows != height))
    throw_data_error(path + ": expected a " + std::to_string(width) + "x" + std::to_string(height) +
                     " depth image (the colour image's size), found " + std::to_string(m.cols) +
                     "x" + std::to_string(m.rows));
  Image img = wrap(m, PixelFormat::kDepth16);
  img.depth_unit_m = unit_m;
  return img;
}

}  // namespace wisp::tum
