#include "ros_messages.hpp"

#include <sensor_msgs/image_encodings.h>

#include <cmath>
#include <cstring>
#include <nlohmann/json.hpp>

#include "wisp/error.hpp"

namespace wisp::ros1 {
namespace {

// compressed_depth_image_transport's ConfigHeader: i32 format, f32 depthParam[2].
constexpr size_t kDepthConfigHeader = 12;
constexpr uint8_t kPngSignature[8] = {0x89, 'P', 'N', 'G', '\r', '\n', 0x1a, '\n'};

uint32_t read_u32_le(const uint8_t* p) {
  return uint32_t{p[0]} | uint32_t{p[1]} << 8 | uint32_t{p[2]} << 16 | uint32_t{p[3]} << 24;
}
uint32_t read_u32_be(const uint8_t* p) {
  return uint32_t{p[3]} | uint32_t{p[2]} << 8 | uint32_t{p[1]} << 16 | uint32_t{p[0]} << 24;
}

bool host_is_big_endian() {
  const uint16_t one = 1;
  uint8_t first;
  std::memcpy(&first, &one, 1);
  return first == 0;
}

// PNG width and height from the IHDR chunk (bytes 16..24 of the file).
void png_size(const uint8_t* p, size_t n, size_t offset, int& w, int& h, const std::string& where) {
  if (n < 24 || std::memcmp(p, kPngSignature, 8) != 0)
    throw DataError(where + ": expected a PNG stream at byte offset " + std::to_string(offset) +
                    " of the CompressedImage data, found " +
                    (n < 24 ? std::to_string(n) + " bytes" : std::string("no PNG signature")));
  w = static_cast<int>(read_u32_be(p + 16));
  h = static_cast<int>(read_u32_be(p + 20));
}

}  // namespace

double to_seconds(const ros::Time& t) { return t.sec + t.nsec * 1e-9; }

ros::Time to_ros_time(double seconds) {
  const double whole = std::floor(seconds);
  int64_t nsec = std::llround((seconds - whole) * 1e9);
  int64_t sec = static_cast<int64_t>(whole);
  if (nsec >= 1000000000) {
    sec += 1;
    nsec -= 1000000000;
  }
  return ros::Time(static_cast<uint32_t>(sec), static_cast<uint32_t>(nsec));
}

Pose3 from_pose_msg(const geometry_msgs::Pose& p, const std::string& where) {
  const Eigen::Quaterniond q(p.orientation.w, p.orientation.x, p.orientation.y, p.orientation.z);
  const Eigen::Vector3d t(p.position.x, p.position.y, p.position.z);
  if (!t.allFinite() || !q.coeffs().allFinite())
    throw DataError(where + ": expected a finite position and orientation, found a NaN or inf");
  if (!(q.norm() > 1e-9))
    throw DataError(where + ": expected a non-zero orientation quaternion, found all zeros");
  return Pose3(t, q);
}

geometry_msgs::Pose to_pose_msg(const Pose3& p) {
  geometry_msgs::Pose m;
  m.position.x = p.t.x();
  m.position.y = p.t.y();
  m.position.z = p.t.z();
  m.orientation.x = p.q.x();
  m.orientation.y = p.q.y();
  m.orientation.z = p.q.z();
  m.orientation.w = p.q.w();
  return m;
}

Image from_image_msg(const sensor_msgs::Image& m, double depth_unit_m, const std::string& where) {
  namespace enc = sensor_msgs::image_encodings;
  Image img;
  img.width = static_cast<int>(m.width);
  img.height = static_cast<int>(m.height);
  int in_bpp = 0;
  if (m.encoding == enc::RGB8) {
    img.format = PixelFormat::kRgb8, in_bpp = 3;
  } else if (m.encoding == enc::BGR8) {
    img.format = PixelFormat::kBgr8, in_bpp = 3;
  } else if (m.encoding == enc::MONO8 || m.encoding == enc::TYPE_8UC1) {
    img.format = PixelFormat::kGray8, in_bpp = 1;
  } else if (m.encoding == enc::TYPE_16UC1 || m.encoding == enc::MONO16) {
    img.format = PixelFormat::kDepth16, in_bpp = 2;
  } else if (m.encoding == enc::TYPE_32FC1) {
    img.format = PixelFormat::kDepth16, in_bpp = 4;
  } else {
    throw DataError(where + ": expected image encoding rgb8, bgr8, mono8, 16UC1 or 32FC1, found '" +
                    m.encoding + "'");
  }
  img.depth_unit_m = depth_unit_m;
  if (m.width == 0 || m.height == 0 || m.width > 1u << 15 || m.height > 1u << 15)
    throw DataError(where + ": expected an image of 1..32768 pixels a side, found " +
                    std::to_string(m.width) + "x" + std::to_string(m.height));
  const size_t row = static_cast<size_t>(m.width) * in_bpp;
  if (m.step < row || m.data.size() < static_cast<size_t>(m.step) * m.height)
    throw DataError(where + ": " + std::to_string(m.width) + "x" + std::to_string(m.height) + " " +
                    m.encoding + " needs step >= " + std::to_string(row) + " and " +
                    std::to_string(row * m.height) + " bytes, found step " +
                    std::to_string(m.step) + " and " + std::to_string(m.data.size()) + " bytes");
  const bool swap = (m.is_bigendian != 0) != host_is_big_endian() && in_bpp > 1 &&
                    img.format == PixelFormat::kDepth16;
  auto out = std::make_shared<std::vector<uint8_t>>(img.raw_size());
  for (uint32_t y = 0; y < m.height; ++y) {
    const uint8_t* src = m.data.data() + static_cast<size_t>(y) * m.step;
    uint8_t* dst = out->data() + static_cast<size_t>(y) * m.width * bytes_per_pixel(img.format);
    if (in_bpp == 4) {  // 32FC1 metres -> 16-bit units
      for (uint32_t x = 0; x < m.width; ++x) {
        uint8_t b[4];
        std::memcpy(b, src + 4 * x, 4);
        if (swap) std::swap(b[0], b[3]), std::swap(b[1], b[2]);
        float v;
        std::memcpy(&v, b, 4);
        const double units = std::isfinite(v) && v > 0 ? std::round(v / depth_unit_m) : 0.0;
        const uint16_t u = units > 65535 ? 0 : static_cast<uint16_t>(units);
        std::memcpy(dst + 2 * x, &u, 2);
      }
    } else {
      std::memcpy(dst, src, row);
      if (swap)
        for (uint32_t x = 0; x < m.width; ++x) std::swap(dst[2 * x], dst[2 * x + 1]);
    }
  }
  img.data = std::move(out);
  return img;
}

sensor_msgs::Image to_image_msg(const Image& raw, double t, const std::string& frame_id) {
  namespace enc = sensor_msgs::image_encodings;
  if (raw.encoded() || !raw.data || raw.data->size() != raw.raw_size())
    throw DataError("ROS image: expected raw pixels of " + std::to_string(raw.width) + "x" +
                    std::to_string(raw.height) + ", found " +
                    (raw.encoded() ? "'" + raw.encoding + "'-encoded bytes" : "a size mismatch"));
  sensor_msgs::Image m;
  m.header.stamp = to_ros_time(t);
  m.header.frame_id = frame_id;
  m.width = static_cast<uint32_t>(raw.width);
  m.height = static_cast<uint32_t>(raw.height);
  switch (raw.format) {
    case PixelFormat::kRgb8: m.encoding = enc::RGB8; break;
    case PixelFormat::kBgr8: m.encoding = enc::BGR8; break;
    case PixelFormat::kGray8: m.encoding = enc::MONO8; break;
    case PixelFormat::kDepth16: m.encoding = enc::TYPE_16UC1; break;
  }
  m.is_bigendian = host_is_big_endian() ? 1 : 0;
  m.step = static_cast<uint32_t>(raw.width * bytes_per_pixel(raw.format));
  m.data = *raw.data;
  return m;
}

CompressedKind parse_compressed_format(const std::string& format, const std::string& where) {
  if (format.find("compressedDepth") != std::string::npos) {
    if (format.find("compressedDepth rvl") != std::string::npos) return CompressedKind::kDepthRvl;
    if (format.find("compressedDepth png") != std::string::npos ||
        format.size() >= 15 && format.compare(format.size() - 15, 15, "compressedDepth") == 0)
      return CompressedKind::kDepthPng;
  } else if (format.find("jpeg") != std::string::npos || format.find("jpg") != std::string::npos) {
    return CompressedKind::kColorJpeg;
  } else if (format.find("png") != std::string::npos) {
    return CompressedKind::kColorPng;
  }
  throw DataError(where + ": expected a CompressedImage format naming jpeg or png (colour) or "
                          "'16UC1; compressedDepth rvl|png' (depth), found '" + format + "'");
}

namespace {

// The fields of the encoded Image a CompressedImage holds, its framing checked; the data is
// left to the caller (a copy, or the message's own bytes).
Image compressed_header(CompressedKind kind, const uint8_t* p, size_t n, PixelFormat color_format,
                        double depth_unit_m, const std::string& where) {
  Image img;
  img.depth_unit_m = depth_unit_m;
  switch (kind) {
    case CompressedKind::kColorJpeg:
    case CompressedKind::kColorPng:
      if (n == 0) throw DataError(where + ": empty CompressedImage data");
      img.format = color_format;
      img.encoding = kind == CompressedKind::kColorJpeg ? "jpeg" : "png";
      return img;
    case CompressedKind::kDepthRvl:
      if (n < kDepthConfigHeader + 8)
        throw DataError(where + ": compressedDepth rvl needs a 20-byte header (config, cols, "
                                "rows), the data ends at byte offset " + std::to_string(n));
      img.format = PixelFormat::kDepth16;
      img.width = static_cast<int>(read_u32_le(p + kDepthConfigHeader));
      img.height = static_cast<int>(read_u32_le(p + kDepthConfigHeader + 4));
      img.encoding = "rvl";  // codec_rvl reads the ROS framing as is
      return img;
    case CompressedKind::kDepthPng:
      if (n <= kDepthConfigHeader)
        throw DataError(where + ": compressedDepth png needs a 12-byte config header and a PNG, "
                                "the data ends at byte offset " + std::to_string(n));
      png_size(p + kDepthConfigHeader, n - kDepthConfigHeader, kDepthConfigHeader, img.width,
               img.height, where);
      img.format = PixelFormat::kDepth16;
      img.encoding = "png";
      return img;
  }
  throw DataError(where + ": unknown CompressedImage kind");
}

}  // namespace

Image from_compressed_msg(const sensor_msgs::CompressedImage& m, PixelFormat color_format,
                          double depth_unit_m, const std::string& where) {
  const CompressedKind kind = parse_compressed_format(m.format, where);
  Image img = compressed_header(kind, m.data.data(), m.data.size(), color_format, depth_unit_m,
                                where);
  const size_t skip = kind == CompressedKind::kDepthPng ? kDepthConfigHeader : 0;
  img.data = std::make_shared<std::vector<uint8_t>>(m.data.begin() + skip, m.data.end());
  return img;
}

Image from_compressed_msg(const sensor_msgs::CompressedImageConstPtr& m, PixelFormat color_format,
                          double depth_unit_m, const std::string& where) {
  const CompressedKind kind = parse_compressed_format(m->format, where);
  if (kind == CompressedKind::kDepthPng)
    return from_compressed_msg(*m, color_format, depth_unit_m, where);
  Image img = compressed_header(kind, m->data.data(), m->data.size(), color_format, depth_unit_m,
                                where);
  // roscpp hands out boost pointers: a deleter holding the message keeps it alive for the
  // Image instead of a 0.2 MB copy of its bytes.
  img.data = std::shared_ptr<const std::vector<uint8_t>>(
      &m->data, [msg = m](const std::vector<uint8_t>*) mutable { msg.reset(); });
  return img;
}

sensor_msgs::CompressedImage to_compressed_msg(const Image& encoded, double t,
                                               const std::string& frame_id) {
  sensor_msgs::CompressedImage m;
  m.header.stamp = to_ros_time(t);
  m.header.frame_id = frame_id;
  if (!encoded.data) throw DataError("ROS compressed image: no data");
  const bool depth = encoded.format == PixelFormat::kDepth16;
  if (depth && encoded.encoding == "rvl") {
    if (encoded.data->size() >= 4 && std::memcmp(encoded.data->data(), "WRVL", 4) == 0)
      throw ConfigError("depth RVL in wisp framing cannot travel as ROS compressedDepth: set the "
                        "codec_rvl `framing: ros`");
    m.format = "16UC1; compressedDepth rvl";
    m.data = *encoded.data;
  } else if (depth && encoded.encoding == "png") {
    m.format = "16UC1; compressedDepth png";
    m.data.assign(kDepthConfigHeader, 0);  // format 0 (INV_DEPTH), depthParam unused for 16UC1
    m.data.insert(m.data.end(), encoded.data->begin(), encoded.data->end());
  } else if (!depth && (encoded.encoding == "jpeg" || encoded.encoding == "png")) {
    const char* order = encoded.format == PixelFormat::kRgb8 ? "rgb8" : encoded.format == PixelFormat::kGray8 ? "mono8" : "bgr8";
    m.format = std::string(order) + "; " + encoded.encoding + " compressed " + order;
    m.data = *encoded.data;
  } else {
    throw ConfigError("ROS compressed image: no ROS framing for " +
                      std::string(depth ? "depth" : "colour") + " encoded as '" +
                      encoded.encoding + "' (depth: rvl or png; colour: jpeg or png)");
  }
  return m;
}

WifiScan wifi_from_json(const std::string& text, const std::string& where, double* t) {
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(text);
  } catch (const nlohmann::json::parse_error& e) {
    throw DataError(where + ": WiFi scan is not JSON (byte offset " + std::to_string(e.byte) + ")");
  }
  if (!j.is_object() || !j.contains("readings") || !j["readings"].is_array())
    throw DataError(where + ": expected a WiFi scan {\"readings\": [...]}, found " +
                    text.substr(0, 60));
  if (j.contains("t")) {
    if (!j["t"].is_number() || !std::isfinite(j["t"].get<double>()))
      throw DataError(where + ": expected \"t\" to be a finite number of seconds");
    if (t) *t = j["t"].get<double>();
  }
  WifiScan scan;
  size_t i = 0;
  for (const auto& r : j["readings"]) {
    const std::string at = where + ": readings[" + std::to_string(i++) + "]";
    if (!r.is_object() || !r.contains("bssid") || !r["bssid"].is_string() ||
        !r.contains("rssi_dbm") || !r["rssi_dbm"].is_number())
      throw DataError(at + ": expected an object with a string bssid and a number rssi_dbm");
    WifiReading w;
    w.bssid = r["bssid"].get<std::string>();
    w.rssi_dbm = r["rssi_dbm"].get<double>();
    if (r.contains("ssid") && r["ssid"].is_string()) w.ssid = r["ssid"].get<std::string>();
    if (r.contains("frequency_mhz") && r["frequency_mhz"].is_number())
      w.frequency_mhz = r["frequency_mhz"].get<double>();
    if (r.contains("age_s") && r["age_s"].is_number()) w.age_s = r["age_s"].get<double>();
    if (!std::isfinite(w.rssi_dbm)) throw DataError(at + ": rssi_dbm is not finite");
    scan.readings.push_back(std::move(w));
  }
  return scan;
}

std::string wifi_to_json(const WifiScan& scan, double t) {
  nlohmann::json readings = nlohmann::json::array();
  for (const auto& r : scan.readings)
    readings.push_back({{"bssid", r.bssid},
                        {"ssid", r.ssid},
                        {"rssi_dbm", r.rssi_dbm},
                        {"frequency_mhz", r.frequency_mhz},
                        {"age_s", r.age_s}});
  // An SSID is any 32 bytes: those that are not UTF-8 become U+FFFD rather than an exception.
  return nlohmann::json{{"t", t}, {"readings", readings}}.dump(
      -1, ' ', false, nlohmann::json::error_handler_t::replace);
}

void RgbdPairer::add_color(double t, Image image) { color_.emplace(t, std::move(image)); }
void RgbdPairer::add_depth(double t, Image image) { depth_.emplace(t, std::move(image)); }

std::optional<RgbdPairer::Pair> RgbdPairer::pop(bool at_end) {
  while (!color_.empty()) {
    const double tc = color_.begin()->first;
    // Depth images too old for this colour image are too old for every later one.
    while (!depth_.empty() && depth_.begin()->first <= tc - max_dt_) {
      depth_.erase(depth_.begin());
      ++dropped_;
    }
    if (depth_.empty()) return std::nullopt;
    // Nearest depth: the first at or after tc, or the one before it.
    auto after = depth_.lower_bound(tc);
    auto best = depth_.end();
    if (after != depth_.end() && after->first - tc < max_dt_) best = after;
    if (after != depth_.begin()) {
      auto before = std::prev(after);
      if (tc - before->first < max_dt_ && (best == depth_.end() || tc - before->first < best->first - tc))
        best = before;
    }
    const bool exact = best != depth_.end() && best->first == tc;
    const bool settled = at_end || depth_.rbegin()->first >= tc;  // no closer depth can come
    if (best != depth_.end() && (exact || settled)) {
      Pair p{tc, std::move(color_.begin()->second), std::move(best->second)};
      color_.erase(color_.begin());
      depth_.erase(best);
      return p;
    }
    if (best == depth_.end() && (at_end || depth_.rbegin()->first >= tc + max_dt_)) {
      color_.erase(color_.begin());  // its depth never came
      ++dropped_;
      continue;
    }
    return std::nullopt;
  }
  return std::nullopt;
}

void RgbdPairer::flush() {
  dropped_ += color_.size() + depth_.size();
  color_.clear();
  depth_.clear();
}

}  // namespace wisp::ros1
