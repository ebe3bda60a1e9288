#pragma once
// Samples: what sources yield, raw sensor data with a timestamp and a stream name. The runtime
// merges all sources by time and hands each sample to the sensors that listen to its stream.
#include <memory>
#include <optional>
#include <string>
#include <type_traits>
#include <variant>
#include <vector>

#include "wisp/geometry.hpp"
#include "wisp/image.hpp"

namespace wisp {

/// Wheel (or any) odometry: the robot's pose in its odometry frame, as integrated by the robot.
/// Sensors turn successive samples into relative-pose measurements.
struct OdometrySample {
  Pose3 pose;
};

/// One range to one identified target (a beacon, a UWB anchor), metres.
struct RangeReading {
  std::string target_id;
  double range_m = 0;
};
struct RangeScan {
  std::vector<RangeReading> readings;
};

/// One access point heard in a WiFi scan.
struct WifiReading {
  std::string bssid;          ///< AP identity (MAC address as text)
  std::string ssid;           ///< network name, may be empty
  double rssi_dbm = 0;        ///< received signal strength
  double frequency_mhz = 0;   ///< channel centre frequency; 0 when unknown
  double age_s = 0;           ///< how long before the scan time this AP was last seen
};
struct WifiScan {
  std::vector<WifiReading> readings;
};

/// Pinhole intrinsics of a camera, pixels.
struct CameraIntrinsics {
  double fx = 0, fy = 0, cx = 0, cy = 0;
  int width = 0, height = 0;
};

/// A colour image and a depth image taken together (depth may be empty for a mono camera).
struct RgbdFrame {
  Image color;
  Image depth;
  CameraIntrinsics intrinsics;
};

/// One reading of the inertial sensors of a phone or a robot at the sample's time. Each part
/// is optional: a source sets what the device measured at that instant (the ilc source merges
/// the accelerometer, gyroscope and rotation-vector lines that share a time).
struct ImuSample {
  /// Specific force in device axes, m/s², gravity included (about +9.81 on the axis pointing
  /// up when the device is at rest), as Android's TYPE_ACCELEROMETER.
  std::optional<Eigen::Vector3d> accelerometer;
  /// Angular rate in device axes, rad/s, right-handed, as Android's TYPE_GYROSCOPE.
  std::optional<Eigen::Vector3d> gyroscope;
  /// Device-to-world rotation, world East-North-Up (x east, y north, z up), as Android's
  /// TYPE_ROTATION_VECTOR: a world vector v_w = orientation * v_device.
  std::optional<Eigen::Quaterniond> orientation;
  /// The device's own accuracy status of `orientation` (Android: 0 unreliable … 3 high);
  /// -1 when the source gives none.
  int orientation_accuracy = -1;
};

/// Ground-truth pose of the robot (body to world), for evaluation only: estimators never see it
/// unless a sensor is configured to use it (e.g. WiFi mapping from ground-truth poses).
struct GroundTruthSample {
  Pose3 pose;
};

/// A payload of a type core does not know, agreed on by a plugin source and a plugin sensor
/// (a barometer, wheel ticks, UWB frames): `type` names it, `data` holds the value. Make one
/// with make_plugin_payload and read it with plugin_payload<T>, which checks the name. The
/// name is the whole contract between the two plugins (typeid is not reliable across shared
/// libraries): make it unique, e.g. prefixed by the plugin's name, and keep one struct layout
/// per name. The value is shared, never changed once made: a sample may go to several sensors.
struct PluginPayload {
  std::string type;
  std::shared_ptr<const void> data;
};

// The last alternative is PluginPayload so that the built-in ones keep their indices.
using SamplePayload = std::variant<OdometrySample, RangeScan, WifiScan, RgbdFrame,
                                   GroundTruthSample, ImuSample, PluginPayload>;

struct Sample {
  double t = 0;        ///< seconds, on the common clock of the run
  std::string stream;  ///< stream name, unique across the sources of a run (e.g. "odom")
  SamplePayload payload;

  template <typename T>
  const T* as() const { return std::get_if<T>(&payload); }
};

template <typename T>
PluginPayload make_plugin_payload(std::string type, T value) {
  return {std::move(type), std::make_shared<const T>(std::move(value))};
}

/// The value of `sample` when it holds a PluginPayload named `type`; nullptr for any other
/// payload or name.
template <typename T>
const T* plugin_payload(const Sample& sample, const std::string& type) {
  const auto* p = sample.as<PluginPayload>();
  if (p == nullptr || p->type != type || p->data == nullptr) return nullptr;
  return static_cast<const T*>(p->data.get());
}

/// What a source declares about each stream it will yield.
struct StreamInfo {
  std::string name;
  /// Index of the payload alternative in SamplePayload (e.g. variant index of WifiScan).
  size_t payload_index = 0;
  double rate_hz = 0;  ///< nominal rate, 0 when irregular or unknown
};

namespace detail {
template <typename T, typename Variant>
struct VariantIndex;
template <typename T, typename... Ts>
struct VariantIndex<T, std::variant<Ts...>> {
  static constexpr size_t value() {
    size_t i = 0;
    bool found = false;
    ((found = found || std::is_same_v<T, Ts>, i += found ? 0 : 1), ...);
    return i;
  }
};
}  // namespace detail

/// Variant index of a payload type, for StreamInfo::payload_index.
template <typename T>
constexpr size_t payload_index_of() {
  return detail::VariantIndex<T, SamplePayload>::value();
}

}  // namespace wisp
