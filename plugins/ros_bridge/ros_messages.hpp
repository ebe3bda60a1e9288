#pragma once
// Conversions between ROS 1 messages and wisp samples, shared by the ros_bridge and rosbag
// sources, the ros_publisher sensor and `wisp stream`. Every malformed message is a DataError
// whose text starts with `where` (a bag file and topic, or a live topic) and says what was
// expected and what was found.
//
// Images:
//   sensor_msgs/Image            rgb8, bgr8, mono8 colour; 16UC1 (mm) or 32FC1 (m) depth
//   sensor_msgs/CompressedImage  colour "jpeg"/"png" (any "...; jpeg compressed ..." format of
//                                image_transport), depth "16UC1; compressedDepth rvl" and
//                                "16UC1; compressedDepth png" / "16UC1; compressedDepth"
//                                (compressed_depth_image_transport: a 12-byte config header,
//                                then for rvl cols, rows and the RVL stream, for png the PNG).
//   Compressed images stay encoded (Image::encoding "jpeg", "png", "rvl"): the runtime decodes
//   them with the codec configured for that encoding (codec_png, codec_rvl).
// WiFi scans travel as std_msgs/String holding JSON (see README.md, "WiFi scan message").
#include <geometry_msgs/Pose.h>
#include <ros/time.h>
#include <sensor_msgs/CompressedImage.h>
#include <sensor_msgs/Image.h>

#include <map>
#include <optional>
#include <string>

#include "wisp/config.hpp"
#include "wisp/sample.hpp"

namespace wisp::ros1 {

/// ROS time as seconds (sec + nsec·1e-9), and back (rounded to the nanosecond).
double to_seconds(const ros::Time& t);
ros::Time to_ros_time(double seconds);

Pose3 from_pose_msg(const geometry_msgs::Pose& p, const std::string& where);
geometry_msgs::Pose to_pose_msg(const Pose3& p);

/// A raw image message as a wisp Image. 16UC1 depth keeps its units (`depth_unit_m`, ROS's
/// convention is millimetres); 32FC1 depth in metres becomes 16-bit in units of depth_unit_m
/// (NaN, inf, <= 0 become 0, "no depth"). Big-endian data is swapped to host order.
Image from_image_msg(const sensor_msgs::Image& m, double depth_unit_m, const std::string& where);
/// A raw wisp Image as a message (rgb8, bgr8, mono8 or 16UC1).
sensor_msgs::Image to_image_msg(const Image& raw, double t, const std::string& frame_id);

/// What a CompressedImage's `format` says it holds.
enum class CompressedKind { kColorJpeg, kColorPng, kDepthRvl, kDepthPng };
CompressedKind parse_compressed_format(const std::string& format, const std::string& where);

/// A CompressedImage as an encoded wisp Image (not decoded). The framing is checked (header
/// size, dimensions in the RVL header, PNG signature) so a truncated message is a DataError
/// here; the codec checks the rest when it decodes. `color_format` is the pixel order the
/// colour decoder is asked for.
Image from_compressed_msg(const sensor_msgs::CompressedImage& m, PixelFormat color_format,
                          double depth_unit_m, const std::string& where);
/// The same for a received message, without copying its bytes where the codec reads them as
/// they are (colour, RVL depth): the Image's data points into the message, which it keeps
/// alive. PNG depth (behind a 12-byte config header) is copied.
Image from_compressed_msg(const sensor_msgs::CompressedImageConstPtr& m, PixelFormat color_format,
                          double depth_unit_m, const std::string& where);
/// An encoded wisp Image as a CompressedImage: "jpeg"/"png" colour; "rvl" depth must be in the
/// ROS framing (codec_rvl `framing: ros`), "png" depth gets the 12-byte config header.
sensor_msgs::CompressedImage to_compressed_msg(const Image& encoded, double t,
                                               const std::string& frame_id);

/// WiFi scans as JSON text (the std_msgs/String fallback message):
///   {"t": 12.5, "readings": [{"bssid": "..", "ssid": "..", "rssi_dbm": -60,
///                             "frequency_mhz": 2412, "age_s": 0.1}, ...]}
/// bssid and rssi_dbm are required; ssid, frequency_mhz, age_s default to "" / 0. "t" (the
/// scan time, seconds; a String has no header) is optional: stored in *t when given.
WifiScan wifi_from_json(const std::string& text, const std::string& where, double* t = nullptr);
std::string wifi_to_json(const WifiScan& scan, double t);

/// Pairs colour and depth images by timestamp, as TUM's associate.py does but online: a colour
/// image is paired with the depth image nearest in time within max_dt (exact stamps pair at
/// once); an image that can no longer be paired (the other stream has moved past it by more
/// than max_dt) is dropped and counted.
class RgbdPairer {
 public:
  explicit RgbdPairer(double max_dt_s) : max_dt_(max_dt_s) {}
  void add_color(double t, Image image);
  void add_depth(double t, Image image);
  struct Pair {
    double t;  ///< the colour image's time
    Image color, depth;
    /// The frame the pair makes with the camera `k`; its size is the colour image's when
    /// that says (a decoded or raw one), else `k`'s.
    RgbdFrame frame(const CameraIntrinsics& k) && {
      RgbdFrame f;
      f.color = std::move(color);
      f.depth = std::move(depth);
      f.intrinsics = k;
      if (f.color.width > 0) f.intrinsics.width = f.color.width, f.intrinsics.height = f.color.height;
      return f;
    }
  };
  /// The next pair, oldest first, once no closer partner can still arrive; `at_end`: no more
  /// images will come (pair what is there).
  std::optional<Pair> pop(bool at_end = false);
  /// The oldest colour image still waiting for its depth (a pair to come has its time).
  std::optional<double> oldest_waiting() const {
    if (color_.empty()) return std::nullopt;
    return color_.begin()->first;
  }
  /// Images dropped unpaired so far (and still waiting, after flush()).
  size_t dropped() const { return dropped_; }
  /// Drops everything still waiting (call after pop(true) returned nullopt).
  void flush();

 private:
  double max_dt_;
  std::multimap<double, Image> color_, depth_;
  size_t dropped_ = 0;
};

}  // namespace wisp::ros1
